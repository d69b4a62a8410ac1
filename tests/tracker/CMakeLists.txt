# One test executable for the tracker library, one test file per source file.
gnep_add_test(NAME test_tracker
  SOURCES
    test_gaussian_noise.cpp
    test_kinematic_model.cpp
    test_road_frame.cpp
    test_steering_law.cpp
    test_sil_tracker.cpp
    test_lane_plan.cpp
    test_lane_change_logic.cpp
    test_trajectory_generator.cpp
    test_nmpc_model.cpp
    test_nmpc_problem.cpp
    test_nmpc.cpp
    test_car_side_tracker.cpp
  LIBS gnep_tracker
  LABELS unit)
# test_nmpc_problem.cpp and test_nmpc_model.cpp check the library's internal
# Ipopt problem; they include its private headers and Ipopt's.
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
target_include_directories(test_tracker PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../../tracker/src)
target_link_libraries(test_tracker PRIVATE PkgConfig::IPOPT)

# The identification of the planner's lateral model (7) from this tracker
# (tools/identify_lateral_fit.cpp) and the committed defaults it produced.
gnep_add_test(NAME test_identify_lateral
  SOURCES test_identify_lateral.cpp
  LIBS identify_lateral_fit
  LABELS unit)
