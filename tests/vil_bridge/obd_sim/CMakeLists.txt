# gnep_vil_obd_sim: the emulated adapter's protocol and faults, its pty, and
# the (17) -> OBD stream (checked against gnep_vil_obd's meter thresholds).
gnep_add_test(NAME test_vil_obd_sim
  SOURCES
    test_drive_to_obd.cpp
    test_elm327_emulator.cpp
    test_pty_adapter.cpp
  LIBS gnep_vil_obd_sim gnep_vil_obd
  LABELS unit)
