<?xml version="1.0" encoding="UTF-8"?>
<!-- Nodes of the 5 km straight two-lane road (issue 15), for scenarios that
     need more road than the 1.5 km one: more CAVs in a longer pattern, longer
     travel distances, a longer warm-up of the flows.
     Geo-referenced exactly as ../two_lane/two_lane.nod.xml: the same UTM zone
     17N projection and the same netOffset, so x = 0 is the same spot near
     Greenville, SC, and the first 1.5 km of this road lie on the short one.
     The road runs along +x (grid east, true bearing 89.25 degrees: see the
     short road's nodes) from x = 0 to x = 5000 m. origBoundary is a lon/lat
     box around it (5 km east at 34.79 N is 0.055 degrees of longitude);
     netconvert copies it but maps with projParameter and netOffset only. -->
<nodes>
    <location netOffset="-380000.00,-3851000.00" convBoundary="0.00,0.00,5000.00,0.00" origBoundary="-82.315,34.790,-82.255,34.800" projParameter="+proj=utm +zone=17 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>
    <node id="west" x="0.00" y="0.00"/>
    <node id="east" x="5000.00" y="0.00"/>
</nodes>
