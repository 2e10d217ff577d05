# The Slurm self-test (scripts/slurm/selftest.sh): a single-node Slurm brought up as plain
# processes, a 4-task array of a small compare, its merge, and byte-identity with the local run.
# Own label (slurm), alone on the machine (RUN_SERIAL: it starts daemons), ports picked free by
# the script, a timeout; skipped (exit 77) when not root. Included from the top-level
# CMakeLists.txt.
if(Y6SIM_BUILD_TESTS)
  find_program(Y6SIM_BASH NAMES bash)
  if(Y6SIM_BASH)
    add_test(NAME SlurmSelfTest
             COMMAND ${Y6SIM_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/slurm/selftest.sh $<TARGET_FILE:y6sim>)
    set_tests_properties(SlurmSelfTest PROPERTIES LABELS slurm RUN_SERIAL TRUE TIMEOUT 180 SKIP_RETURN_CODE 77)
  endif()
endif()
