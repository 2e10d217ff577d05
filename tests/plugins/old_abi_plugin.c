/* A plugin built for another ABI version, for tests/test_external.cpp: y6sim must refuse it
 * with a located error when the scenario is loaded. */
#include "y6sim/control/controller_plugin.h"

__attribute__((visibility("default"))) const y6sim_plugin_api* y6sim_controller_plugin(void) {
  static const y6sim_plugin_api api = {Y6SIM_PLUGIN_ABI_VERSION + 1, Y6SIM_PLUGIN_CONTEXT_VERSION,
                                       Y6SIM_PLUGIN_INPUT_VERSION, Y6SIM_PLUGIN_OUTPUT_VERSION,
                                       0, 0, 0, 0, 0, 0, 0};
  return &api;
}
