# gnep_tracker: low-level vehicle control, plain C++ (no SUMO).
#   SiL side: kinematic model (20) + RK4 + noise, steering law (21).
#   ViL car side: lane-change logic (Fig. 8), trajectory generator (Fig. 9),
#   NMPC (18) on Ipopt.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)

add_library(gnep_tracker STATIC
  src/gaussian_noise.cpp
  src/kinematic_model.cpp
  src/road_frame.cpp
  src/steering_law.cpp
  src/sil_tracker.cpp
  src/lane_plan.cpp
  src/lane_change_logic.cpp
  src/trajectory_generator.cpp
  src/nmpc_model.cpp
  src/nmpc_problem.cpp
  src/nmpc.cpp
  src/car_side_tracker.cpp
)
target_include_directories(gnep_tracker PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gnep_tracker PUBLIC gnep_core Eigen3::Eigen PRIVATE PkgConfig::IPOPT)

# Benchmark driver (not a test): tools/bench_tracker.cpp.
add_executable(bench_tracker ${CMAKE_CURRENT_SOURCE_DIR}/../tools/bench_tracker.cpp)
target_link_libraries(bench_tracker PRIVATE gnep_tracker)

# Identification of the planner's lateral model (7) from this tracker (not a
# test): tools/identify_lateral.cpp. Its fitting code is an object library so
# that tests/tracker/test_identify_lateral.cpp checks the same code.
add_library(identify_lateral_fit OBJECT ${CMAKE_CURRENT_SOURCE_DIR}/../tools/identify_lateral_fit.cpp)
target_include_directories(identify_lateral_fit PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/../tools)
target_link_libraries(identify_lateral_fit PUBLIC gnep_tracker gnep_planner gnep_core)
add_executable(identify_lateral ${CMAKE_CURRENT_SOURCE_DIR}/../tools/identify_lateral.cpp)
target_link_libraries(identify_lateral PRIVATE identify_lateral_fit)
