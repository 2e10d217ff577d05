# Smoke test of the figure and report scripts (scripts/plot.py, scripts/report.py): short flights
# of tests/data/plot_smoke.yaml with every controller, a two-value sweep, the figures and the
# report, checked by tests/test_plots.py. Needs Debian's interpreter, which has matplotlib
# (python3-matplotlib, installed by scripts/install_deps.sh); the default python3 may not.
# Included from the top-level CMakeLists.txt after the test block.
if(Y6SIM_BUILD_TESTS)
  find_program(Y6SIM_PLOT_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH)
  if(Y6SIM_PLOT_PYTHON)
    add_test(NAME PlotsSmoke
             COMMAND ${Y6SIM_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_plots.py
                     --y6sim $<TARGET_FILE:y6sim>
                     --source ${CMAKE_CURRENT_SOURCE_DIR}
                     --work ${CMAKE_CURRENT_BINARY_DIR}/plots_smoke)
    set_tests_properties(PlotsSmoke PROPERTIES TIMEOUT 300 LABELS plots)
    # The agreement counts of REPORT.md on constructed tables (rule 4 of the counts).
    add_test(NAME ReportCounts
             COMMAND ${Y6SIM_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report_counts.py
                     --source ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(ReportCounts PROPERTIES TIMEOUT 60 LABELS plots)
    # The paper's central claims judged from constructed data (issue 26).
    add_test(NAME ReportClaims
             COMMAND ${Y6SIM_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report_claims.py
                     --source ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(ReportClaims PROPERTIES TIMEOUT 60 LABELS plots)
    # The final-hover section of REPORT.md (scripts/report_hover.py) on a constructed results folder.
    add_test(NAME ReportHover
             COMMAND ${Y6SIM_PLOT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_report_hover.py
                     --source ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(ReportHover PROPERTIES TIMEOUT 60 LABELS plots)
  else()
    message(WARNING "/usr/bin/python3 not found: the PlotsSmoke test is not registered")
  endif()
endif()
