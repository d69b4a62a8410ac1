# gnep_core: the SUMO-free basics that two or more modules share (points and
# road poses with units in their names, the default lane width, the input
# error type, angle wrapping, percentiles). Header-only.
add_library(gnep_core INTERFACE)
target_include_directories(gnep_core INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
