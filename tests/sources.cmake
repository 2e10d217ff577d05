# Checks over the source tree itself (docs/architecture.md): the layer rule on the #include lines
# (scripts/check_layers.py), no citation of a document outside the repository
# (scripts/check_self_contained.py), no scenario fact in scripts/*.py (scripts/check_script_facts.py), and tests/test_source_checks.py, which runs both scripts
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
    # No controller name, scenario fact or paper number in scripts/*.py (issue 20, part 8), and
    # the check failing on a tree that has them.
    add_test(NAME ScriptFacts
             COMMAND ${Y6SIM_CHECK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/scripts/check_script_facts.py
                     --root ${CMAKE_CURRENT_SOURCE_DIR} --y6sim $<TARGET_FILE:y6sim>)
    add_test(NAME ScriptFactsCatchViolations
             COMMAND ${Y6SIM_CHECK_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_script_facts.py
                     --source ${CMAKE_CURRENT_SOURCE_DIR} --y6sim $<TARGET_FILE:y6sim>)
    set_tests_properties(Layers SourceChecksCatchViolations ScriptFacts ScriptFactsCatchViolations
                         PROPERTIES TIMEOUT 60 LABELS layers)
    set_tests_properties(SelfContained PROPERTIES TIMEOUT 60 LABELS docs)
  else()
    message(WARNING "python3 not found: the source-tree checks are not registered")
  endif()
endif()
