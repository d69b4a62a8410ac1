gnep_add_test(NAME test_cosim_unit
  SOURCES metrics/test_fuel_model.cpp metrics/test_geometric_collision.cpp metrics/test_run_metrics.cpp
          output/test_atomic_file.cpp output/test_trajectory_log.cpp output/test_run_summary.cpp
          output/test_plan_log.cpp loop/test_scenario.cpp loop/test_scenario_traffic.cpp loop/test_insertion_pattern.cpp
          loop/test_sumo_launch.cpp loop/test_field_table.cpp
          loop/test_controller_registry.cpp
          sweep/test_sweep_plan.cpp sweep/test_sweep_progress.cpp sweep/test_sweep_table.cpp
          sweep/test_sweep_runs.cpp sweep/test_slurm_client.cpp sweep/test_slurm_scripts.cpp
          sweep/test_slurm_submission.cpp sweep/test_process_pool.cpp sweep/test_stop_signals.cpp
          sweep/test_captured_command.cpp
  LIBS gnep_cosim
  ONE_PROCESS)
target_compile_definitions(test_cosim_unit PRIVATE GNEP_DATA_DIR="${CMAKE_SOURCE_DIR}/sumo_nets")
# test_field_table.cpp tests the loop room's private field tables.
target_include_directories(test_cosim_unit PRIVATE ${CMAKE_SOURCE_DIR}/cosim/src/loop)
target_link_libraries(test_cosim_unit PRIVATE yaml-cpp)

# Tests that start a real SUMO (embedded libsumo, or sumo over TraCI).
gnep_add_test(NAME test_cosim_sumo
  SOURCES sumo/test_road_frame.cpp sumo/test_traci_join.cpp sumo/test_traffic_snapshot.cpp loop/test_cosim_run.cpp
          loop/test_cav_plant.cpp loop/test_mpc_controller.cpp loop/test_traffic_run.cpp output/test_birdseye_video.cpp
          loop/test_traffic_insertion.cpp loop/test_scenario_spawn.cpp
          output/test_run_observer.cpp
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
  SOURCES cli/test_main.cpp cli/test_sweep_command.cpp cli/test_sweep_subcommands.cpp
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

# Sweeps on a real Slurm. The fixture slurm_cluster starts a
# private single-node cluster with all its state in build/slurm-test (private
# munge key and socket, free ports) and stops it by PID; slurm_reference runs
# the same sweep with the local engine. Both are skipped (exit 77), and the
# tests skip themselves, when the Debian packages are missing.
if(TARGET gnep-cosim)
  set(GNEP_SLURM_DIR ${CMAKE_BINARY_DIR}/slurm-test)
  set(GNEP_SLURM_REFERENCE_DIR ${CMAKE_BINARY_DIR}/slurm-reference)
  set(GNEP_CLUSTER_SH ${CMAKE_SOURCE_DIR}/tools/slurm/cluster.sh)
  add_test(NAME slurm.cluster_start COMMAND ${GNEP_CLUSTER_SH} start ${GNEP_SLURM_DIR})
  add_test(NAME slurm.cluster_stop COMMAND ${GNEP_CLUSTER_SH} stop ${GNEP_SLURM_DIR})
  add_test(NAME slurm.local_reference
    COMMAND sh -c "${GNEP_CLUSTER_SH} check && rm -rf ${GNEP_SLURM_REFERENCE_DIR} && exec $<TARGET_FILE:gnep-cosim> sweep --set paper --trials 1 --planners gnep,baseline --jobs 1 --no-figures --out ${GNEP_SLURM_REFERENCE_DIR}")
  set_tests_properties(slurm.cluster_start PROPERTIES FIXTURES_SETUP slurm_cluster)
  set_tests_properties(slurm.cluster_stop PROPERTIES FIXTURES_CLEANUP slurm_cluster)
  set_tests_properties(slurm.local_reference PROPERTIES FIXTURES_SETUP slurm_reference)
  set_tests_properties(slurm.cluster_start slurm.cluster_stop slurm.local_reference PROPERTIES
    LABELS slurm SKIP_RETURN_CODE 77 TIMEOUT 300)

  add_executable(test_cosim_slurm sweep/test_slurm_engine.cpp)
  target_link_libraries(test_cosim_slurm PRIVATE gnep_test_support GTest::gtest GTest::gtest_main)
  target_include_directories(test_cosim_slurm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(test_cosim_slurm PRIVATE
    GNEP_DATA_DIR="${CMAKE_SOURCE_DIR}/sumo_nets"
    GNEP_COSIM_BINARY="$<TARGET_FILE:gnep-cosim>"
    GNEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GNEP_SLURM_REFERENCE_DIR="${GNEP_SLURM_REFERENCE_DIR}")
  add_dependencies(test_cosim_slurm gnep-cosim)
  # Listed by hand rather than discovered: their fixture list has a ';'.
  # One core each (gnep_schedule_tests), although the node runs two tasks
  # at once: a sweep spends most of its time waiting for Slurm to start
  # tasks, and a two-core test waited for both cores to be free, which
  # happened only once every other test had ended.
  foreach(t GivesTheLocalEnginesTables CancelledTasksAreRecordedAndResubmissionRunsOnlyTheMissingRuns)
    add_test(NAME test_cosim_slurm.SlurmSweep.${t}
      COMMAND test_cosim_slurm --gtest_filter=SlurmSweep.${t}
      WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
    set_tests_properties(test_cosim_slurm.SlurmSweep.${t} PROPERTIES
      LABELS slurm
      FIXTURES_REQUIRED "slurm_cluster;slurm_reference"
      ENVIRONMENT SLURM_CONF=${GNEP_SLURM_DIR}/slurm.conf
      SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
      RESOURCE_LOCK slurm_node
      TIMEOUT 600)
  endforeach()
endif()

gnep_schedule_tests()
