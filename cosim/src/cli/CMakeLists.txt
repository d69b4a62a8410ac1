# The command line on top of every library (cosim/README.md, room cli/):
# gnep_cli holds the run and sweep commands, gnep-cosim is the command table.
# No library links these.
add_library(gnep_cli STATIC run_command.cpp sweep_command.cpp sweep_subcommands.cpp)
target_link_libraries(gnep_cli PUBLIC gnep_cosim gnep_core)
# The sweep draws its figures with tools/plot_figures.py.
target_compile_definitions(gnep_cli PRIVATE GNEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")

add_executable(gnep-cosim main.cpp)
target_compile_definitions(gnep-cosim PRIVATE GNEP_VERSION="${PROJECT_VERSION}")
target_link_libraries(gnep-cosim PRIVATE gnep_cli gnep_planner_tools gnep_core)
if(TARGET gnep_vil_bridge)
  target_link_libraries(gnep-cosim PRIVATE gnep_vil_bridge)
  target_compile_definitions(gnep-cosim PRIVATE GNEP_HAVE_VIL=1)
endif()
# It lives at build/gnep-cosim, where the README's commands call it.
set_target_properties(gnep-cosim PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
