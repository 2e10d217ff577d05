/* A controller plugin that fails on purpose, for tests/test_external.cpp: a PD on position
 * (k_p 2, k_d 2.2 per axis, acceleration level) that, after `after` updates, does what
 * `fault` says: "none", "error" (update returns Y6SIM_ERROR_RUNTIME with a message), "nan"
 * (a NaN in a_des_W), "create" (create fails at once), "internals" (internals returns
 * Y6SIM_ERROR_RUNTIME) or "print" (prints to stdout in create and every update, which must not
 * reach y6sim's own stdout). Config: {"fault": "...", "after": N}. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "y6sim/control/controller_plugin.h"

enum fault { kNone, kError, kNan, kInternals, kPrint };
typedef struct {
  enum fault fault;
  long after, updates;
} fault_pd;

static y6sim_status create(const char* config, const y6sim_plugin_context* ctx, void** instance, char* error,
                           size_t error_size) {
  (void)ctx;
  if (strstr(config, "\"create\"")) {
    snprintf(error, error_size, "refused on purpose");
    return Y6SIM_ERROR_CONFIG;
  }
  fault_pd* c = calloc(1, sizeof *c);
  if (!c) return Y6SIM_ERROR_RUNTIME;
  c->fault = strstr(config, "\"error\"")       ? kError
             : strstr(config, "\"nan\"")       ? kNan
             : strstr(config, "\"internals\"") ? kInternals
             : strstr(config, "\"print\"")     ? kPrint
                                               : kNone;
  if (c->fault == kPrint) printf("fault_plugin: created\n");
  const char* after = strstr(config, "\"after\":");
  c->after = after ? strtol(after + 8, NULL, 10) : 0;
  *instance = c;
  return Y6SIM_OK;
}

static y6sim_status update(void* instance, const y6sim_plugin_input* in, y6sim_plugin_output* out) {
  fault_pd* c = instance;
  const int faulty = ++c->updates > c->after;
  if (faulty && c->fault == kError) return Y6SIM_ERROR_RUNTIME;
  for (int i = 0; i < 3; ++i) out->a_des_W[i] = 2.0 * (in->p_ref_W[i] - in->p_W[i]) + 2.2 * (in->v_ref_W[i] - in->v_W[i]);
  if (faulty && c->fault == kNan) out->a_des_W[1] = NAN;
  if (c->fault == kPrint) {
    printf("fault_plugin: update %ld\n", c->updates);
    fflush(stdout);
  }
  return Y6SIM_OK;
}

static size_t internal_count(void* instance) { return instance ? 1 : 0; }
static const char* internal_name(void* instance, size_t i) { return instance && i == 0 ? "updates" : NULL; }
static y6sim_status internals(void* instance, double* values, size_t count) {
  const fault_pd* c = instance;
  if (count > 0) values[0] = (double)c->updates;
  return c->fault == kInternals && c->updates > c->after ? Y6SIM_ERROR_RUNTIME : Y6SIM_OK;
}
static const char* last_error(void* instance) {
  const enum fault f = ((fault_pd*)instance)->fault;
  return f == kError || f == kInternals ? "failed on purpose" : NULL;
}
static void destroy(void* instance) { free(instance); }

__attribute__((visibility("default"))) const y6sim_plugin_api* y6sim_controller_plugin(void) {
  static const y6sim_plugin_api api = {Y6SIM_PLUGIN_ABI_VERSION, Y6SIM_PLUGIN_CONTEXT_VERSION, Y6SIM_PLUGIN_INPUT_VERSION,
                                       Y6SIM_PLUGIN_OUTPUT_VERSION, create, update, internal_count, internal_name,
                                       internals, last_error, destroy};
  return &api;
}
