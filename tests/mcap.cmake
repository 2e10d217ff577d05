# The MCAP reader test (tests/mcap/, docs/replay.md "Tests"): a flight with --mcap read
# back by @mcap/core's indexed reader under node. Label `mcap`; skipped (exit 77) only when npm's
# registry cannot be reached. Included from the top-level CMakeLists.txt after the test block.
if(Y6SIM_BUILD_TESTS)
  add_test(NAME McapReader
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tests/mcap/run_test.sh
                   $<TARGET_FILE:y6sim> ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/mcap_test)
  set_tests_properties(McapReader PROPERTIES TIMEOUT 600 LABELS mcap SKIP_RETURN_CODE 77)
endif()
