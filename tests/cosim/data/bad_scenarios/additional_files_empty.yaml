net_file: ../../../../sumo_nets/two_lane/two_lane.net.xml
additional_files: []
