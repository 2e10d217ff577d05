# Checks over the source tree itself (docs/architecture.md): the layer rule on the #include lines
# (scripts/check_layers.py), no citation of a document outside the repository
# (scripts/check_self_contained.py), and tests/test_source_checks.py, which runs both scripts
# on deliberately bad temporary trees so that they are seen to fail. Standard-library Python
# only, so any python3 will do. Included from the top-level CMakeLists.txt.
if(Y6SIM_BUILD_TESTS)
  find_program(Y6SIM_CHECK_PYTHON NAMES python3)
  if(Y6SIM_CHECK_PYTHON)
    add_test(NAME Layers
             COMMAND ${Y6SIM_CHECK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_layers.py
                     --root ${CMAKE_CURRENT_SOURCE_DIR})
    add_test(NAME SelfContained
             COMMAND ${Y6SIM_CHECK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_self_contained.py
                     --root ${CMAKE_CURRENT_SOURCE_DIR})
    add_test(NAME SourceChecksCatchViolations
             COMMAND ${Y6SIM_CHECK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_source_checks.py
                     --source ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(Layers SourceChecksCatchViolations PROPERTIES TIMEOUT 60 LABELS layers)
    set_tests_properties(SelfContained PROPERTIES TIMEOUT 60 LABELS docs)
  else()
    message(WARNING "python3 not found: the source-tree checks are not registered")
  endif()
endif()
