gnep_add_test(NAME test_cosim_unit
  SOURCES metrics/test_fuel_model.cpp metrics/test_geometric_collision.cpp metrics/test_run_metrics.cpp
          output/test_atomic_file.cpp loop/test_scenario.cpp loop/test_sumo_launch.cpp
          sweep/test_sweep_plan.cpp sweep/test_sweep_table.cpp
  LIBS gnep_cosim)
target_compile_definitions(test_cosim_unit PRIVATE GNEP_DATA_DIR="${CMAKE_SOURCE_DIR}/sumo_nets")

# Tests that start a real SUMO (embedded libsumo, or sumo over TraCI).
gnep_add_test(NAME test_cosim_sumo
  SOURCES sumo/test_road_frame.cpp sumo/test_traci_join.cpp loop/test_cosim_run.cpp
          loop/test_cav_plant.cpp loop/test_mpc_controller.cpp output/test_birdseye_video.cpp
  LIBS gnep_cosim
  LABELS sumo)
target_compile_definitions(test_cosim_sumo PRIVATE
  GNEP_DATA_DIR="${CMAKE_SOURCE_DIR}/sumo_nets"
  GNEP_COSIM_BINARY="$<TARGET_FILE:gnep-cosim>"
  SUMO_BINARY="${SUMO_BINARY}")
add_dependencies(test_cosim_sumo gnep-cosim)
target_link_libraries(test_cosim_sumo PRIVATE ${OpenCV_LIBS})
target_include_directories(test_cosim_sumo SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

# The command line as a user meets it: exit status, the one error line, outputs.
gnep_add_test(NAME test_cosim_cli
  SOURCES cli/test_main.cpp cli/test_sweep_command.cpp
  LIBS gnep_cosim
  LABELS sumo)
target_compile_definitions(test_cosim_cli PRIVATE
  GNEP_DATA_DIR="${CMAKE_SOURCE_DIR}/sumo_nets"
  GNEP_COSIM_BINARY="$<TARGET_FILE:gnep-cosim>")
add_dependencies(test_cosim_cli gnep-cosim)

# The committed net is what netconvert builds from its plain-XML sources.
add_test(NAME sumo_nets.two_lane_net_matches_sources
  COMMAND ${CMAKE_SOURCE_DIR}/tools/build_net.sh --check)
set_tests_properties(sumo_nets.two_lane_net_matches_sources PROPERTIES LABELS unit)
