# The libFuzzer target (-DY6SIM_FUZZ=ON, clang): `ctest -L fuzz` replays the kept crash inputs,
# then fuzzes the scenario loader for Y6SIM_FUZZ_SECONDS (default 120 s) from the seed corpus.
set(Y6SIM_FUZZ_SECONDS 120 CACHE STRING "Duration of the fuzz run of ctest -L fuzz (s)")
add_executable(y6sim_fuzz_scenario ${CMAKE_CURRENT_LIST_DIR}/fuzz_scenario.cpp)
target_link_libraries(y6sim_fuzz_scenario PRIVATE y6sim_core yaml-cpp y6sim_warnings)
target_compile_definitions(y6sim_fuzz_scenario PRIVATE Y6SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_options(y6sim_fuzz_scenario PRIVATE -fsanitize=fuzzer)
target_link_options(y6sim_fuzz_scenario PRIVATE -fsanitize=fuzzer)

file(GLOB Y6SIM_FUZZ_REGRESSIONS CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/regressions/*)
add_test(NAME fuzz_regressions COMMAND y6sim_fuzz_scenario ${Y6SIM_FUZZ_REGRESSIONS})
# New inputs go to a corpus folder of the build; the seed corpus in the tree stays as it is.
add_test(NAME fuzz_scenario
         COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                 $<TARGET_FILE:y6sim_fuzz_scenario> -max_total_time=${Y6SIM_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048
                 -dict=${CMAKE_CURRENT_LIST_DIR}/scenario.dict -print_final_stats=1
                 ${CMAKE_BINARY_DIR}/fuzz_corpus ${CMAKE_CURRENT_LIST_DIR}/corpus)
set_tests_properties(fuzz_regressions fuzz_scenario PROPERTIES LABELS fuzz)
set_tests_properties(fuzz_scenario PROPERTIES TIMEOUT 600)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz_corpus)
