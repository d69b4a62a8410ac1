# gnep_vil_obd: the car's measured fuel over OBD-II (issue 16, Sec. III-D-3
# of the paper): an ELM327 reader on a serial device (termios), the pure
# reply parser, the fuel meter with the cut-off rule (19), recorded CSV logs
# and the `obd-fuel` command's implementation. It needs the C++ standard
# library and POSIX only: nothing else of ours, so the car emulator and the
# bridge can both link it. Protocol notes: vil_bridge/OBD.md.
find_package(Threads REQUIRED)

add_library(gnep_vil_obd STATIC
  elm327_reader.cpp
  fuel_meter.cpp
  obd_csv.cpp
  obd_fuel_command.cpp
  obd_poller.cpp
  pid.cpp
  reply_assembler.cpp
  reply_parser.cpp
  reply_status.cpp
  serial_port.cpp
)
target_include_directories(gnep_vil_obd PUBLIC ${PROJECT_SOURCE_DIR}/vil_bridge/include)
target_link_libraries(gnep_vil_obd PUBLIC Threads::Threads)
