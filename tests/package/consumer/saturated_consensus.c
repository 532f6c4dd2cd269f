/* SPDX-License-Identifier: Apache-2.0 */
/* The paper's baseline consensus law (eq. 20 with alpha = 1, ALGORITHM.md section 4) as a plugin
 * built outside tocsim against the installed <tocsim/tocsim_plugin.h>:
 * tau_i = C (qdot_r - k [p_i e_i + sum_{j in N_i} (e_i - e_j)]), e_i = q_i - q_r; the host
 * clamps it to +-tau_max. */
#include <stdlib.h>
#include <tocsim/tocsim_plugin.h>

typedef struct {
  tocsim_plugin_setup setup;
} Law;

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_abi_version(void) { return TOCSIM_PLUGIN_ABI_VERSION; }

TOCSIM_PLUGIN_EXPORT const char* tocsim_plugin_name(void) { return "saturated-consensus"; }

TOCSIM_PLUGIN_EXPORT void* tocsim_plugin_create(const tocsim_plugin_setup* setup) {
  Law* law = (Law*)malloc(sizeof(Law));
  if (law != NULL) law->setup = *setup;
  return law;
}

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_compute(void* handle, const tocsim_plugin_tick* tick,
                                               double* tau, double* alpha) {
  const tocsim_plugin_setup* s = &((Law*)handle)->setup;
  int i, w, p;
  for (i = 0; i < s->n; ++i) {
    double u[2];
    for (w = 0; w < 2; ++w) {
      const double e_i = tick->q[2 * i + w] - tick->q_r[w];
      double sum = s->pinned[i] ? e_i : 0.0;
      for (p = s->in_ptr[i]; p < s->in_ptr[i + 1]; ++p) {
        sum += e_i - (tick->q[2 * s->in_idx[p] + w] - tick->q_r[w]);
      }
      u[w] = tick->qdot_r[w] - s->gain * sum;
    }
    tau[2 * i] = s->c1 * u[0] + s->c2 * u[1];
    tau[2 * i + 1] = s->c2 * u[0] + s->c1 * u[1];
    alpha[i] = 1.0;
  }
  return 0;
}

TOCSIM_PLUGIN_EXPORT void tocsim_plugin_destroy(void* handle) { free(handle); }
