# Unit tests of gnep_vil: no simulator, no network beyond loopback.
gnep_add_test(NAME test_vil_unit
  SOURCES
    test_auth_key.cpp
    test_byte_order.cpp
    test_command_message.cpp
    test_decode_status.cpp
    test_fix_clock.cpp
    test_geo_to_net.cpp
    test_message_frame.cpp
    test_pose_filter.cpp
    test_pose_gate.cpp
    test_pose_measurement.cpp
    test_pose_message.cpp
    test_pose_rate.cpp
    test_replay_guard.cpp
    test_stream_watchdog.cpp
    test_udp_endpoint.cpp
    test_vil_clock.cpp
  LIBS gnep_vil
  LABELS unit)

# OBD-II fuel: the reader against an emulated ELM327 on a pty, the meter, logs.
add_subdirectory(obd)
add_subdirectory(obd_sim)

# The gpsd source against a real gpsd, started by gpsfake on loopback.
# The gpsd tests run alone (RUN_SERIAL), as they did before the real-time
# tests ran beside the others. Beside them, under load, the bridge twice got
# no fix at all from its own gpsd (its own port, its own log; once with no
# other gpsd running): likely the log played before the bridge, slow to
# start on the loaded machine, had connected. Not explained yet; they cost
# the suite about 165 s alone.
find_program(GPSFAKE_BINARY gpsfake REQUIRED)
gnep_add_test(NAME test_vil_gpsd
  SOURCES test_gpsd_source.cpp
  LIBS gnep_vil
  LABELS gpsd
  REALTIME RUN_SERIAL)
target_compile_definitions(test_vil_gpsd PRIVATE GPSFAKE_BINARY="${GPSFAKE_BINARY}")

# The bridge as a user runs it: gnep-cosim vil with a live UDP pose stream
# (real time: the stream and the bridge's loop against the wall clock).
gnep_add_test(NAME test_vil_bridge
  SOURCES bridge/test_bridge_session.cpp bridge/test_vil_obd_bridge.cpp
  LIBS gnep_vil_bridge
  LABELS sumo
  REALTIME NICE 5)
target_compile_definitions(test_vil_bridge PRIVATE GNEP_COSIM_BINARY="$<TARGET_FILE:gnep-cosim>")
add_dependencies(test_vil_bridge gnep-cosim)

# The bridge's session and OBD-II channel without SUMO: the channel against
# the emulated ELM327 on a pty (the live figure against obd-fuel on its log, a
# vanished and a silent device; real time, mostly waiting).
gnep_add_test(NAME test_vil_bridge_unit
  SOURCES
    bridge/test_obd_channel.cpp
    bridge/test_scripted_pose_source.cpp
  LIBS gnep_vil_bridge gnep_vil_obd_sim
  LABELS unit
  REALTIME COST 500)

# The car emulator (vil_bridge/car_sim): its pieces without the network, and
# the gnep-car-sim binary end to end on loopback (the test plays the bridge).
if(TARGET gnep-car-sim)
  gnep_add_test(NAME test_car_sim
    SOURCES
      car_sim/test_car_drive_record.cpp
      car_sim/test_car_obd_adapter.cpp
      car_sim/test_car_plant.cpp
      car_sim/test_car_sim_cli.cpp
      car_sim/test_car_sim_core.cpp
      car_sim/test_car_sim_loopback.cpp
      car_sim/test_car_truth_log.cpp
      car_sim/test_command_to_plan.cpp
    LIBS gnep_car_sim gnep_vil_obd
    LABELS unit)
  target_compile_definitions(test_car_sim PRIVATE GNEP_CAR_SIM_BINARY="$<TARGET_FILE:gnep-car-sim>")
  add_dependencies(test_car_sim gnep-car-sim)
endif()

# The whole ViL loop on loopback, bridge and car emulator as two processes;
# real time, about 100 s, a 17 m/s drive (~35 s), a car that goes silent
# mid-run (~20 s; which version of the car the other CAVs planned against,
# from neighbours.csv), and a car whose OBD-II adapter hiccups (~25 s).
# Real-time tests (REALTIME, tests/CMakeLists.txt "Scheduling"), like the
# gpsd ones and vil_study; the 100 s drive is the longest single test, so
# these start before the other real-time ones.
if(TARGET gnep-car-sim)
  gnep_add_test(NAME test_vil_loop
    SOURCES test_vil_loop.cpp bridge/test_vil_stale_car.cpp bridge/test_vil_obd_hiccup.cpp
    LIBS gnep_vil gnep_car_sim gnep_vil_obd
    LABELS vil
    REALTIME NICE 5 COST 1200)
  target_compile_definitions(test_vil_loop PRIVATE
    GNEP_COSIM_BINARY="$<TARGET_FILE:gnep-cosim>"
    GNEP_CAR_SIM_BINARY="$<TARGET_FILE:gnep-car-sim>")
  add_dependencies(test_vil_loop gnep-cosim gnep-car-sim)
endif()

# tools/vil_study.py (the emulated Table II) end to end, short: one
# sub-scenario, one seed, both planners, the runs stopped at 15 s; then the
# same command again (resumed: nothing runs), and a car that dies mid-run (a
# failed loop, reported). Real-time loops, about a minute.
if(TARGET gnep-car-sim)
  add_test(NAME vil_study.table_runs_provenance_and_a_failing_loop
    COMMAND ${GNEP_LOOP_LAUNCHER} /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tests/vil_bridge/test_vil_study.py
            $<TARGET_FILE:gnep-cosim> $<TARGET_FILE:gnep-car-sim>)
  set_tests_properties(vil_study.table_runs_provenance_and_a_failing_loop PROPERTIES
    LABELS vil TIMEOUT 300 RESOURCE_GROUPS ${GNEP_REALTIME_RESOURCES} COST 1000)
endif()

# The bridge with a real gpsd: an NMEA log replayed by gpsfake in real time;
# a drive of the car emulator at 1, 5, 10 and 20 Hz (the refusal, then four
# drives side by side: about 40 s; beside those four loops, the OBD-II
# tests' adapter timed out, three failures in one run of the suite).
gnep_add_test(NAME test_vil_gpsd_bridge
  SOURCES bridge/test_vil_gpsd_bridge.cpp bridge/test_vil_gnss_rates.cpp
  LIBS gnep_vil_bridge gnep_car_sim gnep_cosim
  LABELS gpsd
  REALTIME RUN_SERIAL)
target_compile_definitions(test_vil_gpsd_bridge PRIVATE
  GPSFAKE_BINARY="${GPSFAKE_BINARY}"
  GNEP_COSIM_BINARY="$<TARGET_FILE:gnep-cosim>")
add_dependencies(test_vil_gpsd_bridge gnep-cosim)

gnep_schedule_tests()
