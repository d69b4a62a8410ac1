<?xml version="1.0" encoding="UTF-8"?>
<!-- Nodes of the straight two-lane road of the paper's scenario.
     Geo-referencing: UTM zone 17N (WGS84), with the net origin placed near
     Greenville, SC (the paper's ITIC test track is there; the exact spot is
     our choice, not the track's survey). netconvert copies this <location>
     into the .net.xml, so Simulation::convertGeo maps GNSS fixes onto the road.
     The road runs along +x from x = 0 to x = 1500 m: grid east of UTM zone
     17, which here (1.3 degrees west of the zone's central meridian) is not
     true east. The meridian convergence is 0.75 degrees: the lane's true
     bearing (course over ground) is 89.25 degrees, and a track written due
     east (constant latitude) from a point on a lane leaves it to the right by
     1.31 cm per metre (0.35 m after 27 m). Test logs take their lat/lon
     from the net's own projection (Simulation::convertGeo). -->
<nodes>
    <location netOffset="-380000.00,-3851000.00" convBoundary="0.00,0.00,1500.00,0.00" origBoundary="-82.315,34.790,-82.300,34.800" projParameter="+proj=utm +zone=17 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>
    <node id="west" x="0.00" y="0.00"/>
    <node id="east" x="1500.00" y="0.00"/>
</nodes>
