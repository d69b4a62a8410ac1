# 32 CAVs among human drivers on the 5 km road: the pattern of mixed_16.yaml
# at twice the size. 32 CAVs at 50 % are 64 slots, 945 m from the rearmost to
# the foremost; with the paper's 600 m of travel the foremost ends at 1545 m,
# beyond the 1.5 km road (tools/scaling.py shortens the travel to 400 m
# there instead). Fields: see README.md in this folder.
name: mixed_32_5km
description: "32 CAVs at 50 % penetration in 1200 veh/h of Krauss/LC2013 traffic on the 5 km road, no impeding vehicle"
net_file: ../two_lane_5km/two_lane_5km.net.xml
additional_files: [../two_lane/vtypes.add.xml]
travel_distance_m: 600
impeding_vehicle: {enabled: false}
max_time_s: 300
traffic:
  # The 150 s of the 1.5 km scenarios scaled by the road: a vehicle at
  # 0.8 x the 17 m/s limit (two standard deviations below the default speed
  # factor) needs 368 s for 5 km, so the whole road holds traffic that
  # entered under the flow.
  warmup_s: 370
  flows:
    - {lane: 0, vehicles_per_hour: 600}
    - {lane: 1, vehicles_per_hour: 600}
  mixed_insertion:
    cavs: 32
    cav_penetration: 0.5
