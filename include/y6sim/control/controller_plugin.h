/* The C ABI of a y6sim controller plugin: a shared library that y6sim loads with dlopen and
 * flies in the same lockstep as a built-in controller (docs/external_controllers.md).
 *
 * A plugin exports one function, `y6sim_controller_plugin`, which returns a table of function
 * pointers and the versions the plugin was built with. y6sim refuses a plugin whose ABI
 * version differs from its own, or whose input, output or context struct version it does not
 * know (a located error when the scenario is loaded, naming both versions; what each version
 * changed: docs/external_controllers.md, "Versions"). Per run y6sim calls:
 *   create(config_json, context, &instance, error, error_size)   the `config:` block as JSON
 *   internal_count / internal_name                                 logged internal signals
 *   update(instance, input, output) at the controller's rate      one setpoint per call
 *   internals(instance, values, count) at each time-series row
 *   destroy(instance)
 * Every call returns a y6sim_status and never throws or longjmps across the boundary (C++
 * plugins catch inside). A non-zero status, a non-finite output field of the controller's
 * level, or a missing library ends the run with status `controller_error` and a message; the
 * rest of a batch goes on. A plugin runs inside the y6sim process: a crash (segfault) inside it
 * takes y6sim down and is out of scope; use an external process for isolation
 * (docs/external_controllers.md, "External processes").
 *
 * Frames and units are those of the built-in controllers (include/y6sim/control/controller.hpp):
 * world frame W is ENU (z up, m), body frame B is FLU, quaternions are (w, x, y, z) and rotate B
 * to W. Only this header is needed to write a plugin; any language that can build a shared
 * library with C linkage can serve. */
#ifndef Y6SIM_CONTROL_CONTROLLER_PLUGIN_H
#define Y6SIM_CONTROL_CONTROLLER_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define Y6SIM_PLUGIN_ABI_VERSION 4u      /* the function table below */
#define Y6SIM_PLUGIN_CONTEXT_VERSION 2u  /* y6sim_plugin_context */
#define Y6SIM_PLUGIN_INPUT_VERSION 4u    /* y6sim_plugin_input */
#define Y6SIM_PLUGIN_OUTPUT_VERSION 2u   /* y6sim_plugin_output */
#define Y6SIM_PLUGIN_MAX_ROTORS 16       /* capacity of the per-rotor arrays; rotor_count of them are used */

/* Status of every call. */
typedef enum y6sim_status {
  Y6SIM_OK = 0,
  Y6SIM_ERROR_CONFIG = 1,   /* create: the config JSON is not what the plugin expects */
  Y6SIM_ERROR_VERSION = 2,  /* a struct version the plugin does not support */
  Y6SIM_ERROR_RUNTIME = 3,  /* update/internals: the controller cannot go on */
  Y6SIM_ERROR_ARGUMENT = 4  /* a null pointer or an index out of range */
} y6sim_status;

/* Nominal vehicle figures and the run's identity, given to create (controller.hpp,
 * ControllerContext). */
typedef struct y6sim_plugin_context {
  uint32_t struct_version;                            /* Y6SIM_PLUGIN_CONTEXT_VERSION */
  double mass_kg;                                     /* nominal mass (kg) */
  double gravity_m_s2;                                /* g (m/s^2) */
  double inertia_kg_m2[3];                            /* principal inertia (kg m^2) */
  double thrust_min_N, thrust_max_N;                  /* collective thrust range (N) */
  double torque_max_N_m[3];                           /* largest torque per axis at hover (N m) */
  double inner_hz, position_hz;                       /* loop rates (Hz) */
  /* The rotor table (docs/models.md, "Rotor table"), rotor i at index i - 1: */
  int32_t rotor_count;                                              /* N, 4 to Y6SIM_PLUGIN_MAX_ROTORS */
  double rotor_position_B_m[Y6SIM_PLUGIN_MAX_ROTORS][3];            /* hub position in B (m) */
  double rotor_axis_B[Y6SIM_PLUGIN_MAX_ROTORS][3];                  /* thrust direction in B (unit) */
  double rotor_spin[Y6SIM_PLUGIN_MAX_ROTORS];                       /* +1 clockwise seen from above, -1 counter-clockwise */
  double rotor_efficiency[Y6SIM_PLUGIN_MAX_ROTORS];                 /* eta (-) */
  double rotor_k_f[Y6SIM_PLUGIN_MAX_ROTORS];                        /* thrust coefficient (N/(rad/s)^2) */
  double rotor_k_tau[Y6SIM_PLUGIN_MAX_ROTORS];                      /* reaction-torque coefficient (N m/(rad/s)^2) */
  double rotor_omega_min_rad_s[Y6SIM_PLUGIN_MAX_ROTORS];            /* lowest speed (rad/s) */
  double rotor_omega_max_rad_s[Y6SIM_PLUGIN_MAX_ROTORS];            /* highest speed (rad/s) */
  uint64_t seed;                                      /* the run's seed */
  const char* scenario;                               /* the scenario's name (UTF-8) */
  int32_t level;                                      /* 0 acceleration ... 4 rotor_speeds (below) */
} y6sim_plugin_context;

/* Levels, as in controller.hpp: which fields of y6sim_plugin_output are read. */
#define Y6SIM_LEVEL_ACCELERATION 0     /* a_des_W */
#define Y6SIM_LEVEL_ATTITUDE_THRUST 1  /* q_sp_WB, thrust_N */
#define Y6SIM_LEVEL_RATES_THRUST 2     /* rate_sp_B, thrust_N */
#define Y6SIM_LEVEL_THRUST_TORQUES 3   /* thrust_N, torque_B */
#define Y6SIM_LEVEL_ROTOR_SPEEDS 4     /* omega_cmd_rad_s */

/* What the controller reads each update (controller.hpp, ControllerInput). */
typedef struct y6sim_plugin_input {
  uint32_t struct_version;  /* Y6SIM_PLUGIN_INPUT_VERSION */
  double t_s;               /* time (s) */
  double dt_s;              /* time since the previous update (s) */
  double p_W[3];            /* estimated position (m) */
  double v_W[3];            /* estimated velocity (m/s) */
  double q_WB[4];           /* measured attitude (w, x, y, z) */
  double omega_B[3];        /* measured body rates (rad/s) */
  double p_ref_W[3];        /* reference position (m) */
  double v_ref_W[3];        /* reference velocity (m/s) */
  double a_ref_W[3];        /* reference acceleration (m/s^2) */
  double j_ref_W[3];        /* reference jerk, da_ref/dt (m/s^3) */
  double yaw_ref_rad;       /* reference heading (rad) */
  double specific_force_B[3];  /* measured specific force (accelerometer, noise and bias included), B (m/s^2) */
  int32_t rotor_count;         /* N */
  double rotor_speeds_rad_s[Y6SIM_PLUGIN_MAX_ROTORS];  /* measured rotor speeds (rad/s), N of them */
  double rotor_health[Y6SIM_PLUGIN_MAX_ROTORS];  /* each rotor's known effectiveness in [0, 1], N of them: 1 healthy,
                                                    less after a detected rotor fault (docs/faults.md) */
} y6sim_plugin_input;

/* The setpoint; only the fields of the controller's level are read and must be finite. */
typedef struct y6sim_plugin_output {
  uint32_t struct_version;                    /* set by y6sim before update */
  double a_des_W[3];                          /* acceleration (m/s^2) */
  double q_sp_WB[4];                          /* desired attitude (w, x, y, z) */
  double rate_sp_B[3];                        /* body rates (rad/s) */
  double torque_B[3];                         /* body torques (N m) */
  double thrust_N;                            /* collective thrust (N) */
  double omega_cmd_rad_s[Y6SIM_PLUGIN_MAX_ROTORS];  /* rotor speed commands (rad/s), rotor_count read */
} y6sim_plugin_output;

/* The function table. `instance` is the plugin's own state of one run. */
typedef struct y6sim_plugin_api {
  uint32_t abi_version;      /* Y6SIM_PLUGIN_ABI_VERSION the plugin was built with */
  uint32_t context_version;  /* Y6SIM_PLUGIN_CONTEXT_VERSION */
  uint32_t input_version;    /* Y6SIM_PLUGIN_INPUT_VERSION */
  uint32_t output_version;   /* Y6SIM_PLUGIN_OUTPUT_VERSION */
  /* A new controller for one run; on failure a message into error[0..error_size). */
  y6sim_status (*create)(const char* config_json, const y6sim_plugin_context* context, void** instance,
                         char* error, size_t error_size);
  /* One update; the output struct holds the previous setpoint on entry. */
  y6sim_status (*update)(void* instance, const y6sim_plugin_input* input, y6sim_plugin_output* output);
  /* Number of logged internal signals, and the name of signal i (valid until destroy). */
  size_t (*internal_count)(void* instance);
  const char* (*internal_name)(void* instance, size_t i);
  /* Current values of the internal signals (count of them). */
  y6sim_status (*internals)(void* instance, double* values, size_t count);
  /* The message of the last failed call, or NULL (valid until the next call). */
  const char* (*last_error)(void* instance);
  void (*destroy)(void* instance);
} y6sim_plugin_api;

/* The one symbol a plugin exports. */
#define Y6SIM_PLUGIN_ENTRY "y6sim_controller_plugin"
typedef const y6sim_plugin_api* (*y6sim_plugin_entry_fn)(void);
const y6sim_plugin_api* y6sim_controller_plugin(void);

#ifdef __cplusplus
}
#endif

#endif /* Y6SIM_CONTROL_CONTROLLER_PLUGIN_H */
