net_file: ../../../../sumo_nets/two_lane/two_lane.net.xml
additional_files: [../../../../sumo_nets/two_lane/vtypes.add.xml]
max_time_s: 2
[a]: 1
