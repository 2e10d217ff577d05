/* custom_pd: a PD position controller at the acceleration level as a y6sim plugin, in C.
 *
 * a_des = k_p (p_ref - p) + k_d (v_ref - v) per axis; k_p, k_d from the `config:` JSON
 * ({"kp_xy": .., "kp_z": .., "kd_xy": .., "kd_z": ..}: 1/s^2 and 1/s, every key required).
 * Logs the position error e_x, e_y, e_z (m). The ABI: y6sim/control/controller_plugin.h. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "y6sim/control/controller_plugin.h"

typedef struct {
  double kp[3], kd[3]; /* 1/s^2, 1/s */
  double e[3];         /* last position error (m) */
} custom_pd;

/* The number after "key": in a flat JSON object (enough for this block of four numbers). */
static int json_number(const char* json, const char* key, double* out) {
  char quoted[64];
  snprintf(quoted, sizeof quoted, "\"%s\"", key);
  const char* at = strstr(json, quoted);
  if (!at) return 0;
  at = strchr(at + strlen(quoted), ':');
  if (!at) return 0;
  char* end = NULL;
  *out = strtod(at + 1, &end);
  return end != at + 1;
}

static y6sim_status create(const char* config_json, const y6sim_plugin_context* ctx, void** instance, char* error,
                           size_t error_size) {
  if (!config_json || !ctx || !instance) return Y6SIM_ERROR_ARGUMENT;
  if (ctx->level != Y6SIM_LEVEL_ACCELERATION) {
    snprintf(error, error_size, "custom_pd flies at the acceleration level only");
    return Y6SIM_ERROR_CONFIG;
  }
  double kp_xy, kp_z, kd_xy, kd_z;
  if (!json_number(config_json, "kp_xy", &kp_xy) || !json_number(config_json, "kp_z", &kp_z) ||
      !json_number(config_json, "kd_xy", &kd_xy) || !json_number(config_json, "kd_z", &kd_z)) {
    snprintf(error, error_size, "config needs kp_xy, kp_z, kd_xy and kd_z, got %s", config_json);
    return Y6SIM_ERROR_CONFIG;
  }
  custom_pd* c = calloc(1, sizeof *c);
  if (!c) return Y6SIM_ERROR_RUNTIME;
  c->kp[0] = c->kp[1] = kp_xy;
  c->kp[2] = kp_z;
  c->kd[0] = c->kd[1] = kd_xy;
  c->kd[2] = kd_z;
  *instance = c;
  return Y6SIM_OK;
}

static y6sim_status update(void* instance, const y6sim_plugin_input* in, y6sim_plugin_output* out) {
  custom_pd* c = instance;
  if (!c || !in || !out) return Y6SIM_ERROR_ARGUMENT;
  if (in->struct_version != Y6SIM_PLUGIN_INPUT_VERSION) return Y6SIM_ERROR_VERSION;
  for (int i = 0; i < 3; ++i) {
    c->e[i] = in->p_ref_W[i] - in->p_W[i];
    out->a_des_W[i] = c->kp[i] * c->e[i] + c->kd[i] * (in->v_ref_W[i] - in->v_W[i]);
  }
  return Y6SIM_OK;
}

static const char* const kNames[3] = {"e_x", "e_y", "e_z"};
static size_t internal_count(void* instance) { return instance ? 3 : 0; }
static const char* internal_name(void* instance, size_t i) { return instance && i < 3 ? kNames[i] : NULL; }
static y6sim_status internals(void* instance, double* values, size_t count) {
  const custom_pd* c = instance;
  if (!c || (!values && count)) return Y6SIM_ERROR_ARGUMENT;
  for (size_t i = 0; i < count && i < 3; ++i) values[i] = c->e[i];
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
