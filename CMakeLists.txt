cmake_minimum_required(VERSION 3.18)
project(y6sim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(Y6SIM_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(Y6SIM_BUILD_TESTS "Build the test binary" ON)
option(Y6SIM_BUILD_BENCH "Build the benchmarks" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(SUNDIALS 6.4 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

# Warnings and sanitizers apply to our own targets only.
add_library(y6sim_warnings INTERFACE)
target_compile_options(y6sim_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(Y6SIM_SANITIZE)
  target_compile_options(y6sim_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                                                  -fno-sanitize-recover=undefined)
  target_link_options(y6sim_warnings INTERFACE -fsanitize=address,undefined)
endif()

# The library's layers, bottom to top (docs/architecture.md); cli/ is the executable's.
set(Y6SIM_LAYERS model environment sensing config control scenario study)
set(Y6SIM_CORE_SOURCES)
foreach(layer IN LISTS Y6SIM_LAYERS)
  file(GLOB layer_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/${layer}/*.cpp)
  list(APPEND Y6SIM_CORE_SOURCES ${layer_sources})
endforeach()
file(GLOB Y6SIM_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/*.cpp)

add_library(y6sim_core STATIC ${Y6SIM_CORE_SOURCES})
target_include_directories(y6sim_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_definitions(y6sim_core PUBLIC Y6SIM_VERSION="${PROJECT_VERSION}")
target_link_libraries(y6sim_core
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE SUNDIALS::cvode_shared SUNDIALS::nvecserial_shared SUNDIALS::sunnonlinsolfixedpoint_shared
          y6sim_warnings)

add_executable(y6sim src/main.cpp ${Y6SIM_CLI_SOURCES})
target_include_directories(y6sim PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(y6sim PRIVATE y6sim_core CLI11::CLI11 y6sim_warnings)

if(Y6SIM_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  file(GLOB Y6SIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/*.cpp)
  add_executable(y6sim_tests ${Y6SIM_TEST_SOURCES})
  target_link_libraries(y6sim_tests PRIVATE y6sim_core GTest::gtest GTest::gtest_main y6sim_warnings)
  target_compile_definitions(y6sim_tests PRIVATE
    Y6SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}"
    Y6SIM_BINARY="$<TARGET_FILE:y6sim>")
  add_dependencies(y6sim_tests y6sim)
  include(GoogleTest)
  gtest_discover_tests(y6sim_tests WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR} DISCOVERY_TIMEOUT 60)
endif()

include(${CMAKE_CURRENT_SOURCE_DIR}/tests/plots.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tests/sources.cmake)

if(Y6SIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB Y6SIM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench/*.cpp)
  add_executable(y6sim_bench ${Y6SIM_BENCH_SOURCES})
  target_link_libraries(y6sim_bench PRIVATE y6sim_core benchmark::benchmark benchmark::benchmark_main
                                            y6sim_warnings)
  target_compile_definitions(y6sim_bench PRIVATE Y6SIM_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
endif()
