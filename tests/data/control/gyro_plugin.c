/* A plugin that reads the gyros (revision 3 of tocsim_plugin.h), for tests/control/plugin_test.cpp:
 * every robot reverses at -tau_max on both wheels for the first 0.1 s (on a pioneer, above the
 * nose-dive onset: the caster lifts and the chassis pitches), then holds 0; alpha_i (logged in the
 * trace) is robot i's pitch rate as the host gave it. */
#include <stddef.h>
#include <stdlib.h>

#include "control/tocsim_plugin.h"

typedef struct {
  int n;
  double tau_max;
} State;

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_abi_version(void) { return TOCSIM_PLUGIN_ABI_VERSION; }

TOCSIM_PLUGIN_EXPORT const char* tocsim_plugin_name(void) { return "gyro-c"; }

TOCSIM_PLUGIN_EXPORT void* tocsim_plugin_create(const tocsim_plugin_setup* setup) {
  State* s = (State*)malloc(sizeof(State));
  if (s == NULL) return NULL;
  s->n = setup->n;
  s->tau_max = setup->tau_max;
  return s;
}

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_message_size(void* handle) {
  (void)handle;
  return 0;
}

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_compute(void* handle, const tocsim_plugin_tick* tick,
                                               double* tau, double* alpha) {
  const State* s = (const State*)handle;
  int i;
  /* a host older than revision 3 has no gyros: refuse to run */
  if (tick->struct_size < offsetof(tocsim_plugin_tick, pitch_rate) + sizeof(double*)) return 3;
  if (tick->pitch_rate == NULL) return 4;
  for (i = 0; i < s->n; ++i) {
    const double t = tick->t < 0.1 ? -s->tau_max : 0.0;
    tau[2 * i] = tau[2 * i + 1] = t;
    alpha[i] = tick->pitch_rate[i];
  }
  return 0;
}

TOCSIM_PLUGIN_EXPORT void tocsim_plugin_destroy(void* handle) { free(handle); }
