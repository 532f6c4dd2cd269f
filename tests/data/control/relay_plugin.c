/* A plugin that talks (revision 1 of tocsim_plugin.h), for tests/control/plugin_test.cpp: pinned
 * robots broadcast the tick number k; every other robot forwards what its first in-neighbour sent
 * it last tick. alpha_i (logged in the trace) is the number robot i holds, -1 before it has heard
 * anything; the torques are zero. On a directed path robot i should hold k - i at tick k. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include "control/tocsim_plugin.h"

typedef struct {
  int n;
  double dt;
  const int32_t* in_ptr;
  const uint8_t* pinned;
} State;

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_abi_version(void) { return TOCSIM_PLUGIN_ABI_VERSION; }

TOCSIM_PLUGIN_EXPORT const char* tocsim_plugin_name(void) { return "relay-c"; }

TOCSIM_PLUGIN_EXPORT void* tocsim_plugin_create(const tocsim_plugin_setup* setup) {
  State* s = (State*)malloc(sizeof(State));
  if (s == NULL) return NULL;
  s->n = setup->n;
  s->dt = setup->dt;
  s->in_ptr = setup->in_ptr;
  s->pinned = setup->pinned;
  return s;
}

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_message_size(void* handle) {
  (void)handle;
  return 1;
}

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_compute(void* handle, const tocsim_plugin_tick* tick,
                                               double* tau, double* alpha) {
  const State* s = (const State*)handle;
  int i;
  /* a host older than revision 1 has no message fields: refuse to run */
  if (tick->struct_size < offsetof(tocsim_plugin_tick, outbox) + sizeof(double*)) return 3;
  if (tick->message_size != 1 || tick->outbox == NULL) return 4;
  for (i = 0; i < s->n; ++i) {
    double v = NAN;
    if (s->pinned[i]) {
      v = floor(tick->t / s->dt + 0.5);
    } else if (s->in_ptr[i + 1] > s->in_ptr[i]) {
      v = tick->inbox[s->in_ptr[i]];
    }
    tick->outbox[i] = v;
    alpha[i] = isnan(v) ? -1.0 : v;
    tau[2 * i] = tau[2 * i + 1] = 0.0;
  }
  return 0;
}

TOCSIM_PLUGIN_EXPORT void tocsim_plugin_destroy(void* handle) { free(handle); }
