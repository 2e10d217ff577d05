# `cmake --install`: the y6sim executable, liby6sim.a, the headers a consumer may use and the
# CMake package y6sim (find_package(y6sim) -> y6sim::core, y6sim::plugin). Included from the
# top-level CMakeLists.txt. The installed headers never include yaml-cpp: config/config.hpp,
# config/canonical.hpp, control/loaders.hpp and scenario/loaders.hpp (the YAML readers, the only
# headers naming ConfigMap) stay in the tree, and tests/install.cmake checks that the installed
# headers expose nothing that is not installed and compiles them all against the package. The library
# is static, so the package config finds the libraries it links (find_dependency).
include(CMakePackageConfigHelpers)

set(Y6SIM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/y6sim)
install(TARGETS y6sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS y6sim_core y6sim_plugin EXPORT y6simTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/include/y6sim DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp" PATTERN "*.h"
        PATTERN "config.hpp" EXCLUDE PATTERN "canonical.hpp" EXCLUDE PATTERN "loaders.hpp" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/generated/include/y6sim/model/version.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/y6sim/model)
install(EXPORT y6simTargets NAMESPACE y6sim:: DESTINATION ${Y6SIM_CMAKE_DIR})
configure_package_config_file(${CMAKE_CURRENT_SOURCE_DIR}/cmake/y6simConfig.cmake.in
                              ${CMAKE_CURRENT_BINARY_DIR}/y6simConfig.cmake INSTALL_DESTINATION ${Y6SIM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/y6simConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
# FindISAL.cmake beside them: ISA-L has no CMake package of its own.
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/y6simConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/y6simConfigVersion.cmake
              ${CMAKE_CURRENT_SOURCE_DIR}/cmake/FindISAL.cmake
        DESTINATION ${Y6SIM_CMAKE_DIR})
