# gnep_vil_obd: PID scaling, the reply parser, the fuel meter, logs and the
# obd-fuel command without a device; the reader and the poller against the
# emulated ELM327 of gnep_vil_obd_sim on a pseudo-terminal, with the
# adapter's timeouts against the wall clock: real-time tests, mostly
# waiting (a late reply takes 4.5 s).
gnep_add_test(NAME test_vil_obd
  SOURCES
    test_elm327_reader.cpp
    test_fuel_meter.cpp
    test_obd_csv.cpp
    test_obd_fuel_command.cpp
    test_obd_poller.cpp
    test_pid.cpp
    test_reply_assembler.cpp
    test_reply_parser.cpp
    test_reply_status.cpp
    test_serial_port.cpp
  LIBS gnep_vil_obd gnep_vil_obd_sim
  LABELS unit
  REALTIME COST 500)
