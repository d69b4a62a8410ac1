# Unit tests of gnep_vil: no simulator, no network beyond loopback.
gnep_add_test(NAME test_vil_unit
  SOURCES
    test_auth_key.cpp
    test_byte_order.cpp
    test_command_message.cpp
    test_decode_status.cpp
    test_geo_to_net.cpp
    test_message_frame.cpp
    test_pose_filter.cpp
    test_pose_measurement.cpp
    test_pose_message.cpp
    test_replay_guard.cpp
    test_stream_watchdog.cpp
    test_udp_endpoint.cpp
    test_vil_clock.cpp
  LIBS gnep_vil
  LABELS unit)

# The gpsd source against a real gpsd, started by gpsfake on loopback.
find_program(GPSFAKE_BINARY gpsfake REQUIRED)
gnep_add_test(NAME test_vil_gpsd
  SOURCES test_gpsd_source.cpp
  LIBS gnep_vil
  LABELS gpsd)
target_compile_definitions(test_vil_gpsd PRIVATE GPSFAKE_BINARY="${GPSFAKE_BINARY}")
