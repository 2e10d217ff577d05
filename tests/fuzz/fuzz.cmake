# The libFuzzer targets (-DY6SIM_FUZZ=ON, clang): `ctest -L fuzz` replays the kept crash inputs
# of each, then fuzzes it for Y6SIM_FUZZ_SECONDS (default 120 s) from its seed corpus:
#   y6sim_fuzz_scenario  the scenario loader and `validate` (corpus/, regressions/, scenario.dict)
#   y6sim_fuzz_run_file  the run-file reader of merge, --resume and check and the manifest
#                        reader of merge and rerun (run_file_corpus/, run_file_regressions/,
#                        run_file.dict)
set(Y6SIM_FUZZ_SECONDS 120 CACHE STRING "Duration of the fuzz run of each target in ctest -L fuzz (s)")
# y6sim_fuzz_target(<name> <source> <seed corpus folder> <kept inputs folder> <dictionary>
#                   <test of the kept inputs> <build folder of new inputs>)
function(y6sim_fuzz_target name source corpus regressions dict regressions_test new_inputs)
  add_executable(y6sim_fuzz_${name} ${CMAKE_CURRENT_LIST_DIR}/${source})
  target_link_libraries(y6sim_fuzz_${name} PRIVATE y6sim_core yaml-cpp y6sim_warnings)
  target_include_directories(y6sim_fuzz_${name} PRIVATE ${CMAKE_SOURCE_DIR}/src)  # study/json_file.hpp
  target_compile_definitions(y6sim_fuzz_${name} PRIVATE Y6SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_options(y6sim_fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(y6sim_fuzz_${name} PRIVATE -fsanitize=fuzzer)

  file(GLOB kept CONFIGURE_DEPENDS LIST_DIRECTORIES false ${CMAKE_CURRENT_LIST_DIR}/${regressions}/*)
  add_test(NAME ${regressions_test} COMMAND y6sim_fuzz_${name} ${kept})
  # New inputs go to a corpus folder of the build; the seed corpus in the tree stays as it is.
  add_test(NAME fuzz_${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   $<TARGET_FILE:y6sim_fuzz_${name}> -max_total_time=${Y6SIM_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                   -dict=${CMAKE_CURRENT_LIST_DIR}/${dict} -print_final_stats=1
                   ${CMAKE_BINARY_DIR}/${new_inputs} ${CMAKE_CURRENT_LIST_DIR}/${corpus})
  set_tests_properties(${regressions_test} fuzz_${name} PROPERTIES LABELS fuzz)
  set_tests_properties(fuzz_${name} PROPERTIES TIMEOUT 600)
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/${new_inputs})
endfunction()
y6sim_fuzz_target(scenario fuzz_scenario.cpp corpus regressions scenario.dict fuzz_regressions fuzz_corpus)
y6sim_fuzz_target(run_file fuzz_run_file.cpp run_file_corpus run_file_regressions run_file.dict
                  fuzz_run_file_regressions fuzz_run_file_corpus)
