# The ViL loop test's fast drive (issue 13: the pose error at injection up to
# 17 m/s): the four CAVs of sub-scenario 1 with the preferences reversed, so
# that the front CAV (cav4, the ViL car in the test) prefers 17 m/s, and no
# impeding vehicle: nothing holds it below its preference.
name: free_road_17
description: "ViL loop test: the front CAV at 17 m/s on a free road"
net_file: ../../../sumo_nets/two_lane/two_lane.net.xml
additional_files: [../../../sumo_nets/two_lane/vtypes.add.xml]
speed_preferences_mps: [8, 11, 14, 17]
cav_spacing_m: 15
cav_start_speed_mps: 0
travel_distance_m: 600
impeding_vehicle: {enabled: false}
