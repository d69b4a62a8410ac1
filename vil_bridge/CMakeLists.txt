# gnep_vil: the vehicle-in-the-loop bridge's building blocks: the
# authenticated UDP pose and command messages, UDP endpoints, the gpsd pose
# source, the Kalman filter, the stream watchdog and the geodetic -> net frame
# interface. Nothing here needs SUMO: geodetic -> net conversion is an
# interface (geo_to_net.hpp) that cosim implements through SumoConnection.
# It uses cosim's headers only (cosim::PointXY, cosim::InputError, both
# header-only) and does not link gnep_cosim, so that the car emulator
# (car_sim/) links it without the simulator. The bridge loop is
# gnep_vil_bridge, below.
# OBD-II fuel (issue 16): libraries of their own, standard library and POSIX
# only (vil_bridge/OBD.md).
add_subdirectory(src/obd)
add_subdirectory(src/obd_sim)

find_package(OpenCV 4 REQUIRED COMPONENTS core video)   # cv::KalmanFilter
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)       # HMAC-SHA256
pkg_check_modules(LIBGPS REQUIRED IMPORTED_TARGET libgps) # gpsd client (3.22)

add_library(gnep_vil STATIC
  auth_key.cpp
  byte_order.cpp
  command_message.cpp
  decode_status.cpp
  geo_to_net.cpp
  gpsd_source.cpp
  message_frame.cpp
  pose_filter.cpp
  pose_measurement.cpp
  pose_message.cpp
  replay_guard.cpp
  stream_watchdog.cpp
  udp_endpoint.cpp
  vil_clock.cpp
)
target_include_directories(gnep_vil PUBLIC ${CMAKE_SOURCE_DIR})
# OpenCV, libcrypto and libgps stay behind the public headers (pimpl), so
# users of gnep_vil need none of their headers.
target_include_directories(gnep_vil SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(gnep_vil
  PRIVATE OpenSSL::Crypto PkgConfig::LIBGPS ${OpenCV_LIBS})

# The bridge loop and the `vil` command: they run cosim's step loop with the
# planner, so they are a library of their own, and the car emulator (which
# needs only the messages above) stays free of cosim and SUMO.
add_library(gnep_vil_bridge STATIC bridge_session.cpp vil_command.cpp)
target_link_libraries(gnep_vil_bridge PUBLIC gnep_vil gnep_cosim gnep_planner)
add_subdirectory(car_sim)
