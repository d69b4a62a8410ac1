<?xml version="1.0" encoding="UTF-8"?>
<!-- One 1500 m edge with two 3.2 m lanes (SUMO's default lane width).
     Lane 0 is the right lane, lane 1 the left lane. The speed limit is the
     paper's maximum speed, 17 m/s. 1500 m holds the scenario with margin: the
     rearmost CAV starts 20 m from the road start (road frame s = 0) and the
     foremost ends at 45 + 600 m; slow CAVs keep driving until the last one has covered its 600 m, which behind the impeding vehicle can take 120 s and more. -->
<edges>
    <edge id="road" from="west" to="east" numLanes="2" speed="17.00" width="3.20"/>
</edges>
