# The Python module `y6sim` (pybind11; docs/python.md): built by default when pybind11 and the
# headers of /usr/bin/python3 are found (pybind11-dev, python3-dev, python3-numpy from
# scripts/install_deps.sh), into <build>/python (`PYTHONPATH=build/python /usr/bin/python3`), and
# installed by `cmake --install` into <prefix>/${Y6SIM_PYTHON_INSTALL_DIR} (default
# lib/y6sim/python: `PYTHONPATH=<prefix>/lib/y6sim/python`). Its tests run with that interpreter
# (python/tests/); without pybind11 they are registered as skipped, with the reason. Included
# from the top-level CMakeLists.txt.
option(Y6SIM_PYTHON "Build the Python module when pybind11 is found" ON)
set(Y6SIM_PYTHON_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/y6sim/python CACHE STRING
    "Where cmake --install puts the Python package y6sim (relative to the prefix)")
set(Y6SIM_PYTHON_REASON "")
if(Y6SIM_PYTHON AND NOT Y6SIM_FUZZ)
  # Debian's interpreter (it has numpy); the default python3 on PATH may be another one.
  if(NOT PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(PYTHON_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter of the Python module")
  endif()
  find_package(pybind11 CONFIG QUIET)
  if(NOT pybind11_FOUND)
    set(Y6SIM_PYTHON_REASON "pybind11 not found (apt-get install pybind11-dev python3-dev python3-numpy)")
  endif()
else()
  set(Y6SIM_PYTHON_REASON "Y6SIM_PYTHON is OFF")
endif()

if(Y6SIM_PYTHON_REASON STREQUAL "")
  # The core again, position-independent, for the shared object (y6sim_core is not: CMakeLists.txt).
  y6sim_core_library(y6sim_core_pic)
  # Hidden symbols: calls inside the library stay direct (no interposition through the PLT).
  set_target_properties(y6sim_core_pic PROPERTIES POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden
                        VISIBILITY_INLINES_HIDDEN ON)
  # NO_EXTRAS: no link-time optimisation (its lto-wrapper note would be the build's only warning;
  # the bindings are thin, the core is compiled without LTO anyway) and no strip.
  pybind11_add_module(y6sim_python MODULE NO_EXTRAS ${CMAKE_CURRENT_LIST_DIR}/src/module.cpp)
  target_link_libraries(y6sim_python PRIVATE y6sim_core_pic y6sim_warnings)
  set_target_properties(y6sim_python PROPERTIES OUTPUT_NAME _core
                        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/y6sim)
  file(GLOB Y6SIM_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_LIST_DIR}/y6sim/*.py)
  foreach(f IN LISTS Y6SIM_PYTHON_FILES)
    get_filename_component(name ${f} NAME)
    configure_file(${f} ${CMAKE_BINARY_DIR}/python/y6sim/${name} COPYONLY)
  endforeach()
  install(TARGETS y6sim_python LIBRARY DESTINATION ${Y6SIM_PYTHON_INSTALL_DIR}/y6sim)
  install(FILES ${Y6SIM_PYTHON_FILES} DESTINATION ${Y6SIM_PYTHON_INSTALL_DIR}/y6sim)
else()
  message(STATUS "y6sim Python module not built: ${Y6SIM_PYTHON_REASON}")
endif()

if(Y6SIM_BUILD_TESTS)
  set(Y6SIM_PYTHON_TEST_SKIP "${Y6SIM_PYTHON_REASON}")
  set(Y6SIM_PYTHON_TEST_ENV "PYTHONPATH=${CMAKE_BINARY_DIR}/python")
  if(Y6SIM_PYTHON_TEST_SKIP STREQUAL "" AND Y6SIM_SANITIZE)
    # An ASan-instrumented extension in the uninstrumented interpreter: the ASan runtime must be
    # the first library loaded (LD_PRELOAD), and the interpreter's own allocations at exit are not
    # ours to report (detect_leaks=0; the C++ tests keep leak detection). UBSan's runtime is a
    # dependency of the module and loads with it. GCC's shared runtime is libasan.so, clang's
    # (with UBSan's handlers) libclang_rt.asan-<arch>.so.
    set(Y6SIM_ASAN_RUNTIME libasan.so)
    if(CMAKE_CXX_COMPILER_ID MATCHES "Clang")
      set(Y6SIM_ASAN_RUNTIME libclang_rt.asan-${CMAKE_SYSTEM_PROCESSOR}.so)
    endif()
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=${Y6SIM_ASAN_RUNTIME}
                    OUTPUT_VARIABLE Y6SIM_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
    # The C++ runtime too: ASan finds the real __cxa_throw when it starts, and the interpreter
    # does not link libstdc++ (without it the first C++ exception aborts in ASan's interceptor).
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so
                    OUTPUT_VARIABLE Y6SIM_LIBSTDCXX OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(IS_ABSOLUTE "${Y6SIM_LIBASAN}" AND EXISTS "${Y6SIM_LIBASAN}")
      set(Y6SIM_PRELOAD "${Y6SIM_LIBASAN}")
      if(IS_ABSOLUTE "${Y6SIM_LIBSTDCXX}" AND EXISTS "${Y6SIM_LIBSTDCXX}")
        string(APPEND Y6SIM_PRELOAD ":${Y6SIM_LIBSTDCXX}")
      endif()
      list(APPEND Y6SIM_PYTHON_TEST_ENV "LD_PRELOAD=${Y6SIM_PRELOAD}" "ASAN_OPTIONS=detect_leaks=0")
    else()
      set(Y6SIM_PYTHON_TEST_SKIP "no shared ASan runtime to preload into ${PYTHON_EXECUTABLE} (${CMAKE_CXX_COMPILER} -print-file-name=${Y6SIM_ASAN_RUNTIME} gives '${Y6SIM_LIBASAN}')")
    endif()
  endif()
  if(Y6SIM_PYTHON_TEST_SKIP STREQUAL "")
    add_test(NAME PythonModule
             COMMAND ${PYTHON_EXECUTABLE} ${CMAKE_CURRENT_LIST_DIR}/tests/test_module.py
                     --y6sim $<TARGET_FILE:y6sim> --work ${CMAKE_BINARY_DIR}/python_tests
             WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
    set_tests_properties(PythonModule PROPERTIES ENVIRONMENT "${Y6SIM_PYTHON_TEST_ENV}"
                         TIMEOUT 300 LABELS python)
    # The installed package imports from its documented path and flies (tests/install.cmake's
    # prefix; the install tests are not registered in a sanitizer build).
    if(NOT Y6SIM_SANITIZE)
      add_test(NAME PythonModuleInstalled
               COMMAND ${PYTHON_EXECUTABLE} -c "import y6sim, sys; r = y6sim.run(sys.argv[1], 'pid_pos', series=False); print(y6sim.__file__, r.status)"
                       ${CMAKE_CURRENT_SOURCE_DIR}/tests/data/plot_smoke.yaml)
      set_tests_properties(PythonModuleInstalled PROPERTIES
                           ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/test-install/${Y6SIM_PYTHON_INSTALL_DIR}"
                           FIXTURES_REQUIRED y6sim_installed LABELS "python;install" TIMEOUT 120
                           PASS_REGULAR_EXPRESSION "test-install/.*/y6sim/__init__.py completed")
    endif()
  else()
    # Registered, so that ctest shows it skipped and why.
    add_test(NAME PythonModule COMMAND ${CMAKE_COMMAND} -E echo "skipped: ${Y6SIM_PYTHON_TEST_SKIP}")
    set_tests_properties(PythonModule PROPERTIES SKIP_REGULAR_EXPRESSION "skipped:" LABELS python)
  endif()
endif()
