/* A plugin built for ABI version 1 (six rotors, before issue 21), for tests/test_external.cpp:
 * y6sim must refuse it with a located error naming both versions when the scenario is loaded. */
#include "y6sim/control/controller_plugin.h"

__attribute__((visibility("default"))) const y6sim_plugin_api* y6sim_controller_plugin(void) {
  static const y6sim_plugin_api api = {1u, 1u, 1u, 1u, 0, 0, 0, 0, 0, 0, 0};
  return &api;
}
