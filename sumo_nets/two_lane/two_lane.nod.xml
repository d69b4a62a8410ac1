<?xml version="1.0" encoding="UTF-8"?>
<!-- Nodes of the straight two-lane road of the paper's scenario.
     Geo-referencing: UTM zone 17N (WGS84), with the net origin placed near
     Greenville, SC (the paper's ITIC test track is there; the exact spot is
     our choice, not the track's survey). netconvert copies this <location>
     into the .net.xml, so Simulation::convertGeo maps GNSS fixes onto the road.
     The road runs due east from x = 0 to x = 1500 m. -->
<nodes>
    <location netOffset="-380000.00,-3851000.00" convBoundary="0.00,0.00,1500.00,0.00" origBoundary="-82.315,34.790,-82.300,34.800" projParameter="+proj=utm +zone=17 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>
    <node id="west" x="0.00" y="0.00"/>
    <node id="east" x="1500.00" y="0.00"/>
</nodes>
