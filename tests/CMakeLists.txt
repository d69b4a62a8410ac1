include(GoogleTest)

# The fuzz build's coverage instrumentation (top CMakeLists.txt) is for the
# code under test; test code needs none, and compiles and runs faster
# without it. tests/fuzz/ adds it back for the harnesses.
if(GNEP_FUZZ)
  get_directory_property(gnep_test_options COMPILE_OPTIONS)
  list(REMOVE_ITEM gnep_test_options -fsanitize=fuzzer-no-link)
  set_directory_properties(PROPERTIES COMPILE_OPTIONS "${gnep_test_options}")
endif()

# Unity builds of the test executables: twelve test files per translation
# unit. Each test file spent most of its compile time on what every test
# file repeats (gtest's and the standard library's templates, instantiated
# and optimised once per file). A cold build of the test executables on 2
# cores, measured: one file per unit 228 s, six 112 s, twelve 99 s, all of
# an executable's in one 94 s; twelve keeps the largest unit (the planner's)
# at about 20 s to recompile after an edit, against 32 s in one. A
# helper in a test file's anonymous namespace must therefore have a name no
# other test file of its executable uses: shared helpers go in the module's
# test support header. The sanitizer build (tools/sanitizer_build.sh) turns
# it off, so that a test file that compiles only thanks to another's
# includes still fails to build there.
option(GNEP_UNITY_TESTS "compile the test executables as unity builds" ON)

# Scheduling. Two kinds of test share the machine:
# - batch tests compute as fast as they can (the planner's Bonmin and Ipopt
#   checks, the SUMO runs): one core each, at nice 10;
# - real-time tests keep loops against the wall clock (the ViL loop on
#   loopback, the bridge fed by gpsd or UDP): they use a small part of a
#   core, but must get it when their loop wakes. Beside batch tests at equal
#   priority the car emulator fell behind on a loaded machine; at nice 10 the
#   batch tests yield to them, and they run beside the batch tests instead of
#   alone, at most three at a time. Among them, those that run a whole ViL
#   loop (SUMO, the planner, the car emulator: bursts of tens of ms of CPU)
#   run at nice 5, below the light ones whose deadlines are a tenth of a
#   second (the OBD-II reader on a pty: beside the loops at equal priority
#   its adapter's initialisation once timed out). The gpsd tests are
#   real-time too, but still run alone (tests/vil_bridge/CMakeLists.txt).
# ctest_resources.json (written here from the machine's core count) is the
# resource spec that ctest reads from the build, so `ctest -j 5` on 2 cores
# runs two batch tests and up to three real-time ones at once.
cmake_host_system_information(RESULT gnep_cores QUERY NUMBER_OF_LOGICAL_CORES)
file(WRITE ${CMAKE_BINARY_DIR}/ctest_resources.json
  "{\"version\": {\"major\": 1, \"minor\": 0},\n"
  " \"local\": [{\"cores\": [{\"id\": \"0\", \"slots\": ${gnep_cores}}],\n"
  "             \"realtime\": [{\"id\": \"0\", \"slots\": 3}]}]}\n")
set(CTEST_RESOURCE_SPEC_FILE ${CMAKE_BINARY_DIR}/ctest_resources.json PARENT_SCOPE)
set(GNEP_BATCH_RESOURCES "cores:1")
set(GNEP_REALTIME_RESOURCES "realtime:1")
find_program(NICE_BINARY nice REQUIRED)
set(GNEP_BATCH_LAUNCHER ${NICE_BINARY} -n 10)
set(GNEP_LOOP_LAUNCHER ${NICE_BINARY} -n 5)

# The tests mirror the sources: tests/<module>/[<room>/]test_<file>.cpp, one
# test executable per module (or per kind of test within it).
# gtest_discover_tests registers every TEST as its own CTest entry, so each runs
# in its own process: libsumo allows one simulation per process.
#
# gnep_add_test(NAME target SOURCES a.cpp b.cpp LIBS lib... [LABELS l...]
#               [REALTIME [NICE n]] [RUN_SERIAL] [ONE_PROCESS]
#               [RESOURCE_LOCK lock] [COST c])
# REALTIME: its tests keep loops against the wall clock (see "Scheduling"
# below); the others are batch tests. NICE: a real-time test's nice value
# (default 0).
# ONE_PROCESS: one CTest entry runs all of the executable's tests in one
# process, for an executable whose tests start no simulator but whose start
# is slow (libsumo is bound eagerly, BIND_NOW: 0.14 s a process).
# RUN_SERIAL: the test runs with no other test beside it.
# RESOURCE_LOCK: no two tests holding the same lock run at once.
# COST: with no timings of an earlier run (a fresh build), ctest starts the
# highest cost first; by default 1000 for real-time tests, the longest
# chains, and 0 for batch tests.
function(gnep_add_test)
  cmake_parse_arguments(T "REALTIME;RUN_SERIAL;ONE_PROCESS" "NAME;RESOURCE_LOCK;COST;NICE" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  if(GNEP_UNITY_TESTS)
    set_target_properties(${T_NAME} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 12)
  endif()
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} gnep_test_support GTest::gtest GTest::gtest_main)
  # The helpers every test tree shares are gnep_test_support (tests/support);
  # a module's own helpers (test_support.h, ...) sit in its test folder.
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${T_NAME} PRIVATE
    GNEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    GNEP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  if("unit" IN_LIST T_LABELS)
    set_property(GLOBAL APPEND PROPERTY GNEP_UNIT_TEST_TARGETS ${T_NAME})
  endif()
  if(T_REALTIME)
    set(resources ${GNEP_REALTIME_RESOURCES})
    set(cost 1000)
    if(T_NICE)
      set_target_properties(${T_NAME} PROPERTIES CROSSCOMPILING_EMULATOR "${NICE_BINARY};-n;${T_NICE}")
    endif()
  else()
    set(resources ${GNEP_BATCH_RESOURCES})
    set(cost 0)
    # CMake before 3.29 has no TEST_LAUNCHER; this property is what it puts
    # in front of every command of the target's tests (and of the discovery).
    set_target_properties(${T_NAME} PROPERTIES CROSSCOMPILING_EMULATOR "${GNEP_BATCH_LAUNCHER}")
  endif()
  if(T_COST)
    set(cost ${T_COST})
  endif()
  set(lock)
  if(T_RESOURCE_LOCK)
    set(lock RESOURCE_LOCK ${T_RESOURCE_LOCK})
  endif()
  if(T_RUN_SERIAL)
    list(APPEND lock RUN_SERIAL TRUE)
  endif()
  # A GTEST_SKIP is reported by CTest as skipped, not passed, so that CI
  # (which fails on a test that did not run) sees it.
  set(properties LABELS "${T_LABELS}" TIMEOUT 300 SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]"
                 RESOURCE_GROUPS "${resources}" COST ${cost} ${lock})
  if(T_ONE_PROCESS)
    add_test(NAME ${T_NAME} COMMAND ${GNEP_BATCH_LAUNCHER} $<TARGET_FILE:${T_NAME}>)
    set_tests_properties(${T_NAME} PROPERTIES ${properties})
  else()
    gtest_discover_tests(${T_NAME} TEST_PREFIX "${T_NAME}." DISCOVERY_TIMEOUT 60 PROPERTIES ${properties})
  endif()
endfunction()

# gnep_schedule_tests(): every test that add_test() registered in the calling
# directory and that has no resources yet takes a core per PROCESSORS (a
# CMake before 3.28 sets test properties only from the test's own directory,
# so each CMakeLists.txt with add_test() calls it last).
# project.every_test_is_scheduled fails on a test left without resources.
function(gnep_schedule_tests)
  get_property(tests DIRECTORY PROPERTY TESTS)
  foreach(t IN LISTS tests)
    get_test_property(${t} RESOURCE_GROUPS groups)
    if(groups)
      continue()
    endif()
    get_test_property(${t} PROCESSORS n)
    if(NOT n GREATER 1)
      set(n 1)
    endif()
    set_tests_properties(${t} PROPERTIES RESOURCE_GROUPS "cores:${n}")
  endforeach()
endfunction()

add_subdirectory(support)

foreach(dir core planner tracker cosim vil_bridge)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt AND dir IN_LIST GNEP_FOLDERS)
    add_subdirectory(${dir})
  endif()
endforeach()

# The fuzz harnesses (tests/fuzz/README.md): label fuzz.
add_subdirectory(fuzz)

# `unit_tests`: every executable of the unit label and what it runs, so that
# a build for the unit tests alone (the sanitizer build of
# tools/sanitizer_build.sh) need not build the benchmarks and tools.
get_property(gnep_unit_targets GLOBAL PROPERTY GNEP_UNIT_TEST_TARGETS)
add_custom_target(unit_tests)
add_dependencies(unit_tests ${gnep_unit_targets})

# CI runs .ci/run, which must run the README's test command.
add_test(NAME project.ci_runs_the_readme_test_command
  COMMAND sh -c "cmd=$(grep -E '^bash tools/setup.sh --tests && ctest ' README.md) && test -n \"$cmd\" && grep -qxF \"$cmd\" .ci/run"
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(project.ci_runs_the_readme_test_command PROPERTIES LABELS unit)

# The layout of .clang-format on every C++ file (tools/check_format.sh; it
# names the files that differ). Skipped without clang-format 14: another
# version lays the same code out differently.
add_test(NAME project.format COMMAND bash ${CMAKE_SOURCE_DIR}/tools/check_format.sh)
set_tests_properties(project.format PROPERTIES LABELS unit SKIP_RETURN_CODE 77)

# The module layering of ARCHITECTURE.md (tools/check_layering.py states the
# rules): no target exports the repo root; the modules, cosim's rooms and
# vil_bridge's libraries include only what stands below them; only cosim's
# sumo room includes SUMO; tests/support includes only itself and the
# standard library.
# The second test plants a violation of each rule and expects it reported.
add_test(NAME project.layering
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layering.py ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR})
add_test(NAME project.layering_check_detects_violations
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_layering.py --self-test)
set_tests_properties(project.layering project.layering_check_detects_violations PROPERTIES LABELS unit)

# The published studies (tools/check_results.py): every table of results/
# recomputed from its runs.csv, every provenance.json complete, nothing in a
# study folder that its tool did not write. The second test perturbs a copy
# of each folder (a runs.csv value, a provenance field, a row, a stray file)
# and expects each reported.
add_test(NAME project.results COMMAND ${GNEP_BATCH_LAUNCHER} /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_results.py)
add_test(NAME project.results_check_detects_perturbations
  COMMAND ${GNEP_BATCH_LAUNCHER} /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/check_results.py --self-test)
set_tests_properties(project.results project.results_check_detects_perturbations PROPERTIES LABELS unit TIMEOUT 120)

# Regression on 2 cores: the four sub-scenarios x seeds 1-3 for gnep and
# baseline, two runs at a time, against tests/regression/golden.json
# (tools/regression.py states the tolerances; `tools/regression.py update
# build` regenerates). Its self-test runs nothing: perturbed copies of the
# golden file must fail, the golden file itself must pass.
if(TARGET gnep-cosim)
  add_test(NAME regression.paper_subscenarios
    COMMAND ${GNEP_BATCH_LAUNCHER} /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/regression.py check ${CMAKE_BINARY_DIR})
  set_tests_properties(regression.paper_subscenarios PROPERTIES LABELS regression TIMEOUT 600 PROCESSORS 2)
endif()
add_test(NAME regression.golden_check_detects_perturbations
  COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/regression.py self-test ${CMAKE_BINARY_DIR})
set_tests_properties(regression.golden_check_detects_perturbations PROPERTIES LABELS "regression;unit")

# Every test has its resources (the scheduling above): none runs unplanned
# beside the real-time ones.
add_test(NAME project.every_test_is_scheduled
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_scheduling.py ${CMAKE_BINARY_DIR})
set_tests_properties(project.every_test_is_scheduled PROPERTIES LABELS unit)

gnep_schedule_tests()
