# A consumer of the installed y6sim package (tests/install.cmake): every installed header in one
# translation unit, and a program that flies a scenario through the library, linked with
# y6sim::core alone.
cmake_minimum_required(VERSION 3.18)
project(y6sim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(y6sim 0.1 REQUIRED)

get_target_property(y6sim_include y6sim::core INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE headers RELATIVE ${y6sim_include} ${y6sim_include}/y6sim/*.hpp ${y6sim_include}/y6sim/*.h)
set(text "// Generated: every installed y6sim header.\n")
foreach(h IN LISTS headers)
  string(APPEND text "#include \"${h}\"\n")
endforeach()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp "${text}")

add_executable(fly ${CMAKE_CURRENT_SOURCE_DIR}/fly.cpp ${CMAKE_CURRENT_BINARY_DIR}/all_headers.cpp)
target_link_libraries(fly PRIVATE y6sim::core)
target_compile_options(fly PRIVATE -Wall -Wextra)
