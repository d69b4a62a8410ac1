<?xml version="1.0" encoding="UTF-8"?>

<!-- generated on 2026-12-15 07:31:34 by Eclipse SUMO netconvert Version 1.15.0
<configuration xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/netconvertConfiguration.xsd">

    <input>
        <node-files value="two_lane_5km.nod.xml"/>
        <edge-files value="two_lane_5km.edg.xml"/>
    </input>

    <output>
        <output-file value="/work/main/sumo_nets/two_lane_5km/two_lane_5km.net.xml.tmp"/>
    </output>

    <processing>
        <offset.disable-normalization value="true"/>
    </processing>

    <junctions>
        <no-turnarounds value="true"/>
    </junctions>

    <report>
        <xml-validation value="never"/>
        <no-warnings value="true"/>
    </report>

</configuration>
-->

<net version="1.9" junctionCornerDetail="5" limitTurnSpeed="5.50" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://sumo.dlr.de/xsd/net_file.xsd">

    <location netOffset="-380000.00,-3851000.00" convBoundary="0.00,0.00,5000.00,0.00" origBoundary="-82.315000,34.790000,-82.255000,34.800000" projParameter="+proj=utm +zone=17 +ellps=WGS84 +datum=WGS84 +units=m +no_defs"/>

    <edge id="road" from="west" to="east" priority="-1">
        <lane id="road_0" index="0" speed="17.00" length="5000.00" width="3.20" shape="0.00,-4.80 5000.00,-4.80"/>
        <lane id="road_1" index="1" speed="17.00" length="5000.00" width="3.20" shape="0.00,-1.60 5000.00,-1.60"/>
    </edge>

    <junction id="east" type="dead_end" x="5000.00" y="0.00" incLanes="road_0 road_1" intLanes="" shape="5000.00,-6.40 5000.00,0.00"/>
    <junction id="west" type="dead_end" x="0.00" y="0.00" incLanes="" intLanes="" shape="0.00,0.00 0.00,-6.40"/>

</net>
