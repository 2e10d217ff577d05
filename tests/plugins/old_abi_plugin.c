/* A plugin built for an older ABI, for tests/test_external.cpp: built once per old version
 * (OLD_ABI 1: six rotors, before issue 21; OLD_ABI 2: no reference jerk, before issue 23; OLD_ABI 3:
 * no rotor health, before issue 22; the
 * versions of docs/external_controllers.md, "Versions"). y6sim must refuse each with a located
 * error naming both versions when the scenario is loaded. */
#include "y6sim/control/controller_plugin.h"

#ifndef OLD_ABI
#error "build with -DOLD_ABI=<version>"
#endif

__attribute__((visibility("default"))) const y6sim_plugin_api* y6sim_controller_plugin(void) {
  /* What a plugin of that version reports (ABI 1 had every struct at 1, ABI 2 at 2): y6sim refuses
   * on the ABI version first. */
  static const y6sim_plugin_api api = {OLD_ABI, OLD_ABI, OLD_ABI, OLD_ABI, 0, 0, 0, 0, 0, 0, 0};
  return &api;
}
