# gnep_cosim: the SUMO side (libsumo / libtraci), the step loop, metrics,
# outputs and the command line. The only folder besides vil_bridge/ that
# includes SUMO headers.
add_library(gnep_cosim STATIC
  atomic_file.cpp
  birdseye_video.cpp
  cav_plant.cpp
  command_line.cpp
  controller_registry.cpp
  cosim_run.cpp
  fuel_model.cpp
  process_pool.cpp
  geometric_collision.cpp
  mpc_controller.cpp
  plan_log.cpp
  road_frame.cpp
  run_command.cpp
  run_metrics.cpp
  run_summary.cpp
  scenario.cpp
  scenario_spawn.cpp
  sumo_connection_libsumo.cpp
  sumo_connection_traci.cpp
  solve_command.cpp
  sumo_launch.cpp
  sweep_command.cpp
  sweep_plan.cpp
  sweep_progress.cpp
  sweep_table.cpp
  traffic_snapshot.cpp
  trajectory_log.cpp
  # sweeps on either engine (issue 14): shared run directories, collect, status, Slurm
  captured_command.cpp
  slurm_client.cpp
  slurm_engine.cpp
  slurm_scripts.cpp
  slurm_submission.cpp
  stop_signals.cpp
  sweep_collect.cpp
  sweep_runs.cpp
  sweep_status.cpp
  sweep_subcommands.cpp
  sweep_task.cpp
)
target_include_directories(gnep_cosim PUBLIC ${CMAKE_SOURCE_DIR})
target_include_directories(gnep_cosim SYSTEM PRIVATE ${LIBSUMO_INCLUDE_DIR})
target_compile_definitions(gnep_cosim PRIVATE GNEP_DATA_DIR="${CMAKE_SOURCE_DIR}/sumo_nets"
  GNEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(gnep_cosim
  PUBLIC nlohmann_json::nlohmann_json gnep_tracker gnep_planner
  PRIVATE yaml-cpp ${LIBSUMOCPP} ${LIBTRACICPP} ${OpenCV_LIBS})
target_include_directories(gnep_cosim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
# The gnep-cosim program is defined at the top level, after vil_bridge/.
