# gnep_vil: the vehicle-in-the-loop bridge's building blocks: the
# authenticated UDP pose and command messages, UDP endpoints, the gpsd pose
# source, the Kalman filter, the stream watchdog and the geodetic -> net frame
# interface. Nothing here needs SUMO: geodetic -> net conversion is an
# interface (geo_to_net.hpp) that cosim implements through SumoConnection.
# It uses cosim's headers only (cosim::PointXY, cosim::InputError, both
# header-only) and does not link gnep_cosim, so that cosim can link gnep_vil
# for the bridge loop without a cycle, and gnep_vil builds on its own
# (GNEP_FOLDERS=vil_bridge).
find_package(OpenCV 4 REQUIRED COMPONENTS core video)   # cv::KalmanFilter
find_package(OpenSSL 3 REQUIRED COMPONENTS Crypto)       # HMAC-SHA256
pkg_check_modules(LIBGPS REQUIRED IMPORTED_TARGET libgps) # gpsd client (3.22)

add_library(gnep_vil STATIC
  auth_key.cpp
  bridge_session.cpp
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
  vil_command.cpp
)
target_include_directories(gnep_vil PUBLIC ${CMAKE_SOURCE_DIR})
# OpenCV, libcrypto and libgps stay behind the public headers (pimpl), so
# users of gnep_vil need none of their headers.
target_include_directories(gnep_vil SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The bridge loop and the `vil` command run cosim's step loop with the
# planner; gnep_cosim itself does not link gnep_vil, so there is no cycle.
target_link_libraries(gnep_vil
  PUBLIC gnep_cosim gnep_planner
  PRIVATE OpenSSL::Crypto PkgConfig::LIBGPS ${OpenCV_LIBS})
add_subdirectory(car_sim)
