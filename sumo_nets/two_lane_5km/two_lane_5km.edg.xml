<?xml version="1.0" encoding="UTF-8"?>
<!-- One 5000 m edge, otherwise the short road's (../two_lane/two_lane.edg.xml):
     two 3.2 m lanes (SUMO's default width), lane 0 right, lane 1 left, the
     paper's maximum speed of 17 m/s as the limit. The same edge id, "road",
     so a scenario moves to this net by its net_file alone. -->
<edges>
    <edge id="road" from="west" to="east" numLanes="2" speed="17.00" width="3.20"/>
</edges>
