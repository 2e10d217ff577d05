# The installed package, tested as a user would use it (docs/external_controllers.md,
# "Installing"): `cmake --install` into the build folder, no yaml-cpp or nlohmann header among
# the installed ones and no header or type they name left uninstalled (a check shown to fail on
# doctored copies), the out-of-tree plugin of examples/custom_controller built against the
# package and flown by the installed y6sim, and a consumer linked with y6sim::core alone
# (tests/install_consumer). Included from the top-level CMakeLists.txt.
if(Y6SIM_BUILD_TESTS AND NOT Y6SIM_SANITIZE AND NOT Y6SIM_FUZZ)
  set(prefix ${CMAKE_BINARY_DIR}/test-install)
  set(build_args -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release
                 -DCMAKE_C_COMPILER=${CMAKE_C_COMPILER} -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
  # Into an emptied prefix, so that a header no longer installed does not linger.
  add_test(NAME InstallPackage
           COMMAND sh -c "\"$0\" -E rm -rf \"$1\" && \"$0\" --install \"$2\" --prefix \"$1\""
                   ${CMAKE_COMMAND} ${prefix} ${CMAKE_BINARY_DIR})
  add_test(NAME InstalledHeadersKeepYamlPrivate
           COMMAND ${CMAKE_COMMAND} -DPREFIX=${prefix} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_installed_headers.cmake)
  # The same check on doctored copies of the installed headers: it must fail on each.
  add_test(NAME InstalledHeadersCheckFails
           COMMAND ${CMAKE_COMMAND} -DPREFIX=${prefix} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}
                   -DWORK=${CMAKE_BINARY_DIR}/test-installed-headers-check
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/check_installed_headers_fails.cmake)
  add_test(NAME BuildCustomController
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/examples/custom_controller
                   -DBUILD=${CMAKE_BINARY_DIR}/test-custom-controller "-DARGS=${build_args}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/build_project.cmake)
  add_test(NAME FlyCustomController
           COMMAND ${prefix}/bin/y6sim run scenarios/circle.yaml
                   --include ${CMAKE_BINARY_DIR}/test-custom-controller/controller.yaml --controller custom_pd
                   --out ${CMAKE_BINARY_DIR}/test-custom-controller/out
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  add_test(NAME ConsumerLinksCoreAlone
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${CMAKE_CURRENT_SOURCE_DIR}/tests/install_consumer
                   -DBUILD=${CMAKE_BINARY_DIR}/test-consumer "-DARGS=${build_args}"
                   "-DRUN=${CMAKE_BINARY_DIR}/test-consumer/fly;${CMAKE_CURRENT_SOURCE_DIR}/scenarios/circle.yaml;pid_pos"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/build_project.cmake)
  set_tests_properties(InstallPackage PROPERTIES FIXTURES_SETUP y6sim_installed TIMEOUT 120 LABELS install)
  set_tests_properties(InstalledHeadersKeepYamlPrivate InstalledHeadersCheckFails ConsumerLinksCoreAlone PROPERTIES
                       FIXTURES_REQUIRED y6sim_installed TIMEOUT 300 LABELS install)
  set_tests_properties(BuildCustomController PROPERTIES FIXTURES_REQUIRED y6sim_installed
                       FIXTURES_SETUP y6sim_custom_controller TIMEOUT 300 LABELS install)
  set_tests_properties(FlyCustomController PROPERTIES FIXTURES_REQUIRED "y6sim_installed;y6sim_custom_controller"
                       PASS_REGULAR_EXPRESSION "circle / custom_pd / seed 1: completed" TIMEOUT 120 LABELS install)
  set_tests_properties(ConsumerLinksCoreAlone PROPERTIES PASS_REGULAR_EXPRESSION "y6sim [0-9.]+ completed rmse=")
endif()

# The README's command for the Python controller: it must fly and appear in the tables.
if(Y6SIM_BUILD_TESTS)
  add_test(NAME ReadmeComparePythonPd
           COMMAND y6sim compare scenarios/circle.yaml --include examples/python_pd/controller.yaml
                   --controllers pid_pos,python_pd --jobs 2 --out ${CMAKE_BINARY_DIR}/test-readme-python-pd
           WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  set_tests_properties(ReadmeComparePythonPd PROPERTIES PASS_REGULAR_EXPRESSION "\\| python_pd \\| 1/1 \\|"
                       TIMEOUT 120 LABELS examples)
endif()
