# Unit tests of gnep_core.
gnep_add_test(NAME test_core
  SOURCES test_command_line.cpp
  LIBS gnep_core
  LABELS unit)
