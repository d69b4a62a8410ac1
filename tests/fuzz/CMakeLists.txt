# libFuzzer harnesses (README.md in this folder): one executable per
# harness, fuzz_<name>, from fuzz_<name>.cpp, its seed corpus in
# corpus/<name>/. Each is a CTest test fuzz.<name> with label fuzz that
# fuzzes for GNEP_FUZZ_SECONDS from a fixed seed. They need clang with
# libFuzzer and the sanitizer build (GNEP_FUZZ, top CMakeLists.txt). Any
# other build registers none, so that its suite has no test that cannot run
# (a skipped test fails CI); there `ctest -L fuzz --no-tests=error` fails
# with "No tests were found", and configuring says why.
set(gnep_fuzz_harnesses pose_decoder command_decoder gpsd_fix obd_reply instance scenario)
# Wall-time bound of each harness under ctest. 10 s: enough for every seed
# and some thousands of mutations of the parsers (the pose decoder does
# about 10^5 per second), and six harnesses on two cores keep CI's fuzz part
# near one minute; the long run of README.md is done by hand.
set(GNEP_FUZZ_SECONDS 10 CACHE STRING "seconds each fuzz harness runs under ctest")

set(gnep_fuzz_libs_pose_decoder gnep_vil)
set(gnep_fuzz_libs_command_decoder gnep_vil)
set(gnep_fuzz_libs_gpsd_fix gnep_vil)
set(gnep_fuzz_libs_obd_reply gnep_vil_obd)
set(gnep_fuzz_libs_instance gnep_planner)
set(gnep_fuzz_libs_scenario gnep_cosim nlohmann_json::nlohmann_json)

add_custom_target(fuzz_harnesses)
foreach(name ${gnep_fuzz_harnesses})
  # A partial build (GNEP_FOLDERS) leaves out the harnesses of what it leaves out.
  set(have_libs TRUE)
  foreach(lib ${gnep_fuzz_libs_${name}})
    if(NOT TARGET ${lib})
      set(have_libs FALSE)
    endif()
  endforeach()
  if(NOT have_libs)
    continue()
  endif()
  if(GNEP_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE ${gnep_fuzz_libs_${name}})
    target_include_directories(fuzz_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
    target_compile_definitions(fuzz_${name} PRIVATE GNEP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
    target_compile_options(fuzz_${name} PRIVATE -fsanitize=fuzzer-no-link)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    add_dependencies(fuzz_harnesses fuzz_${name})
    # New inputs go to a scratch corpus in the build tree (the first
    # directory), never into the committed seeds; crashes to artifacts/.
    # The reproducers of crashes fixed (regressions/<name>/) run first with
    # the seeds.
    set(work ${CMAKE_BINARY_DIR}/fuzz/${name})
    set(gnep_fuzz_regressions_${name})
    if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
      set(gnep_fuzz_regressions_${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
    endif()
    add_test(NAME fuzz.${name}
      COMMAND sh -c "rm -rf '${work}' && mkdir -p '${work}/corpus' '${work}/artifacts' && exec \"$0\" \"$@\""
        $<TARGET_FILE:fuzz_${name}> -seed=1 -max_total_time=${GNEP_FUZZ_SECONDS} -print_final_stats=1 -timeout=30
        -artifact_prefix=${work}/artifacts/ ${work}/corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}
        ${gnep_fuzz_regressions_${name}})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  endif()
endforeach()
if(NOT GNEP_FUZZ)
  message(STATUS "tests/fuzz: no fuzz tests in this build: the harnesses need clang with libFuzzer in the "
                 "sanitizer build (tools/sanitizer_build.sh; tests/fuzz/README.md)")
endif()

gnep_schedule_tests()
