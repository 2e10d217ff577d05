# cmake -DPREFIX=dir -DSOURCE=dir -DWORK=dir -P check_installed_headers_fails.cmake: shows that
# check_installed_headers.cmake can fail. Copies the installed headers of PREFIX into WORK, spoils
# one header per case (a forward-declared ConfigMap, a ConfigMap& parameter, an include of
# control/loaders.hpp, a YAML::Node member, a type of a src/ header), and requires the check to
# fail on each, naming the header and the culprit; a mention of ConfigMap in a comment alone
# must pass.
cmake_minimum_required(VERSION 3.18)  # the policies of if(IN_LIST) and the like
if(NOT PREFIX OR NOT SOURCE OR NOT WORK)
  message(FATAL_ERROR "usage: cmake -DPREFIX=dir -DSOURCE=dir -DWORK=dir -P check_installed_headers_fails.cmake")
endif()
set(check ${CMAKE_CURRENT_LIST_DIR}/check_installed_headers.cmake)
set(victim y6sim/control/registry.hpp)

# case name|the text appended to the victim header ('@' for ';', '\n' for a line break)|what the
# check's output must contain (absent: the check must pass).
set(cases
  "forward_declaration|namespace y6sim { class ConfigMap@ }|names ConfigMap, a type of include/y6sim/config/config.hpp"
  "parameter|namespace y6sim { void load(ConfigMap& m)@ }|names ConfigMap"
  "include|#include \"y6sim/control/loaders.hpp\"|includes y6sim/control/loaders.hpp, which is not installed"
  "yaml_namespace|namespace YAML { class Node@ }|names the namespace YAML"
  "src_type|namespace y6sim { struct TrajectoryKindSpec@ }|names TrajectoryKindSpec, a type of src/scenario/trajectories/kind.hpp"
  "comment_only|// ConfigMap and YAML::Node in a comment are no type exposed\n/* nor ConfigMap here */|")
foreach(c IN LISTS cases)
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 name)
  list(GET parts 1 text)
  list(LENGTH parts n)
  set(expect "")
  if(n GREATER 2)
    list(GET parts 2 expect)
  endif()
  string(REPLACE "\\n" "\n" text "${text}")
  string(REPLACE "@" ";" text "${text}")
  set(dir ${WORK}/${name})
  file(REMOVE_RECURSE ${dir})
  file(COPY ${PREFIX}/include DESTINATION ${dir})
  file(APPEND ${dir}/include/${victim} "\n${text}\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -DPREFIX=${dir} -DSOURCE=${SOURCE} -P ${check}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(expect STREQUAL "")
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "case ${name}: the check failed on a header it should accept:\n${err}")
    endif()
  else()
    if(rc EQUAL 0)
      message(FATAL_ERROR "case ${name}: the check passed a header that ${expect}")
    endif()
    string(FIND "\n${err}" "\n${victim}:" at_victim)
    string(FIND "${err}" "${expect}" at_expect)
    if(at_victim EQUAL -1 OR at_expect EQUAL -1)
      message(FATAL_ERROR "case ${name}: the check failed without naming ${victim} and '${expect}':\n${err}")
    endif()
  endif()
  message(STATUS "case ${name}: as expected")
endforeach()
