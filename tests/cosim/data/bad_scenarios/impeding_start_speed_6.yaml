net_file: ../../../../sumo_nets/two_lane/two_lane.net.xml
additional_files: [../../../../sumo_nets/two_lane/vtypes.add.xml]
max_time_s: 2
impeding_vehicle:
  start_speed_mps: 6
