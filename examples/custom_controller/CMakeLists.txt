# An out-of-tree controller plugin built against the installed y6sim package
# (docs/external_controllers.md, "Plugins"):
#   cmake --install build --prefix "$HOME/.local"          # in the y6sim tree
#   cmake -S examples/custom_controller -B build-plugin -DCMAKE_PREFIX_PATH="$HOME/.local"
#   cmake --build build-plugin
#   y6sim run scenarios/circle.yaml --include build-plugin/controller.yaml --controller custom_pd
# The plugin needs only the C header (y6sim::plugin); nothing of y6sim is linked into it.
cmake_minimum_required(VERSION 3.18)
project(custom_controller LANGUAGES C)

find_package(y6sim 0.1 REQUIRED)

add_library(custom_pd MODULE custom_pd.c)
target_link_libraries(custom_pd PRIVATE y6sim::plugin m)
target_compile_options(custom_pd PRIVATE -Wall -Wextra -Wpedantic)
set_target_properties(custom_pd PROPERTIES PREFIX "lib" C_VISIBILITY_PRESET hidden)

# The block that names the plugin, next to the library (paths are relative to the block's file).
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/controller.yaml.in ${CMAKE_CURRENT_BINARY_DIR}/controller.yaml @ONLY)
