/* A plugin that shows what it is given of the reference, for tests/test_external.cpp: a PD on
 * position (k_p 2, k_d 2.2 per axis, acceleration level) that logs, as internal signals, the
 * time of its last update, the reference jerk j_ref_W it received then (ABI 3) and the known
 * health of rotor 1 (ABI 4). */
#include <stdlib.h>

#include "y6sim/control/controller_plugin.h"

typedef struct {
  double t_s, j_ref_W[3], health_1;
} reference_pd;

static const char* const kNames[] = {"t_in", "j_ref_x", "j_ref_y", "j_ref_z", "health_1"};

static y6sim_status create(const char* config, const y6sim_plugin_context* ctx, void** instance, char* error,
                           size_t error_size) {
  (void)config, (void)ctx, (void)error, (void)error_size;
  reference_pd* c = calloc(1, sizeof *c);
  if (!c) return Y6SIM_ERROR_RUNTIME;
  *instance = c;
  return Y6SIM_OK;
}

static y6sim_status update(void* instance, const y6sim_plugin_input* in, y6sim_plugin_output* out) {
  reference_pd* c = instance;
  c->t_s = in->t_s;
  c->health_1 = in->rotor_health[0];
  for (int i = 0; i < 3; ++i) {
    c->j_ref_W[i] = in->j_ref_W[i];
    out->a_des_W[i] = 2.0 * (in->p_ref_W[i] - in->p_W[i]) + 2.2 * (in->v_ref_W[i] - in->v_W[i]);
  }
  return Y6SIM_OK;
}

static size_t internal_count(void* instance) { return instance ? 5 : 0; }
static const char* internal_name(void* instance, size_t i) { return instance && i < 5 ? kNames[i] : NULL; }
static y6sim_status internals(void* instance, double* values, size_t count) {
  const reference_pd* c = instance;
  const double v[5] = {c->t_s, c->j_ref_W[0], c->j_ref_W[1], c->j_ref_W[2], c->health_1};
  for (size_t i = 0; i < count && i < 5; ++i) values[i] = v[i];
  return Y6SIM_OK;
}
static const char* last_error(void* instance) {
  (void)instance;
  return NULL;
}
static void destroy(void* instance) { free(instance); }

__attribute__((visibility("default"))) const y6sim_plugin_api* y6sim_controller_plugin(void) {
  static const y6sim_plugin_api api = {Y6SIM_PLUGIN_ABI_VERSION, Y6SIM_PLUGIN_CONTEXT_VERSION, Y6SIM_PLUGIN_INPUT_VERSION,
                                       Y6SIM_PLUGIN_OUTPUT_VERSION, create, update, internal_count, internal_name,
                                       internals, last_error, destroy};
  return &api;
}
