# gnep_core: the SUMO-free basics that two or more modules share (points and
# road poses with units in their names, the default lane width and step
# lengths, the input error type, angle wrapping, percentiles, the option
# parser of the programs' commands, the fuel model (17) that cosim and the car
# emulator both use).
add_library(gnep_core STATIC src/command_line.cpp src/fuel_model.cpp src/input_error.cpp)
target_include_directories(gnep_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
