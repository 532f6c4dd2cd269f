/* SPDX-License-Identifier: Apache-2.0 */
/* timeopt-local-c: the distributed time-optimal law (ALGORITHM.md section 4, `timeopt-local`)
 * re-implemented in plain C through the plugin ABI of tocsim_plugin.h. Each robot scales its own
 * nominal consensus torque (paper eq. 20) so its own busiest motor sits at tau_max, with alpha
 * capped at alpha_max. Its trace equals the built-in law's (tests/control/plugin_test.cpp), so it
 * doubles as the reference for writing a plugin. */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include <tocsim/tocsim_plugin.h>

typedef struct {
  int n;
  const int32_t* in_ptr;
  const int32_t* in_idx;
  const uint8_t* pinned;
  double c1, c2, tau_max, gain, alpha_max;
  /* a heterogeneous team (revision 4): each robot's own c1, c2, tau_max; NULL when all alike */
  const double *robot_c1, *robot_c2, *robot_tau_max;
} Law;

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_abi_version(void) { return TOCSIM_PLUGIN_ABI_VERSION; }

TOCSIM_PLUGIN_EXPORT const char* tocsim_plugin_name(void) { return "timeopt-local-c"; }

TOCSIM_PLUGIN_EXPORT void* tocsim_plugin_create(const tocsim_plugin_setup* setup) {
  Law* law;
  /* every field this plugin reads must be there */
  if (setup->struct_size < offsetof(tocsim_plugin_setup, alpha_max) + sizeof(double)) return NULL;
  if (setup->n < 1 || !(setup->tau_max > 0.0) || !(setup->alpha_max > 0.0)) return NULL;
  law = (Law*)malloc(sizeof(Law));
  if (law == NULL) return NULL;
  law->n = setup->n;
  law->in_ptr = setup->in_ptr;
  law->in_idx = setup->in_idx;
  law->pinned = setup->pinned;
  law->c1 = setup->c1;
  law->c2 = setup->c2;
  law->tau_max = setup->tau_max;
  law->gain = setup->gain;
  law->alpha_max = setup->alpha_max;
  law->robot_c1 = law->robot_c2 = law->robot_tau_max = NULL;
#if defined(TOCSIM_PLUGIN_ABI_REVISION) && TOCSIM_PLUGIN_ABI_REVISION >= 4
  /* read only when the host's struct has them (a host before revision 4 does not) */
  if (setup->struct_size >= offsetof(tocsim_plugin_setup, robot_tau_max) + sizeof(const double*)) {
    law->robot_c1 = setup->robot_c1;
    law->robot_c2 = setup->robot_c2;
    law->robot_tau_max = setup->robot_tau_max;
  }
#endif
  return law;
}

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_compute(void* handle, const tocsim_plugin_tick* tick,
                                               double* tau, double* alpha) {
  const Law* law = (const Law*)handle;
  const double* q = tick->q;
  int i, k;
  for (i = 0; i < law->n; ++i) {
    const double qR = q[2 * i], qL = q[2 * i + 1];
    /* this robot's own model in a heterogeneous team, else the team's */
    const double c1 = law->robot_c1 ? law->robot_c1[i] : law->c1;
    const double c2 = law->robot_c2 ? law->robot_c2[i] : law->c2;
    const double tau_max = law->robot_tau_max ? law->robot_tau_max[i] : law->tau_max;
    double sR = 0.0, sL = 0.0, uR, uL, t0R, t0L, peak, a;
    /* pinning term p_i e_i with e_i = q_i - q_r, then the neighbour terms sum (q_i - q_j) */
    if (law->pinned[i]) {
      sR = qR - tick->q_r[0];
      sL = qL - tick->q_r[1];
    }
    for (k = law->in_ptr[i]; k < law->in_ptr[i + 1]; ++k) {
      const int j = law->in_idx[k];
      sR += qR - q[2 * j];
      sL += qL - q[2 * j + 1];
    }
    /* desired wheel accelerations u_i (eq. 20), nominal torques C u_i (eq. 10) */
    uR = tick->qdot_r[0] - law->gain * sR;
    uL = tick->qdot_r[1] - law->gain * sL;
    t0R = c1 * uR + c2 * uL;
    t0L = c2 * uR + c1 * uL;
    /* this robot's busiest motor sits at tau_max, alpha capped; alpha_max when idle */
    peak = fmax(fabs(t0R), fabs(t0L));
    a = peak > 0.0 ? fmin(tau_max / peak, law->alpha_max) : law->alpha_max;
    /* exactly zero where the nominal torque is zero, so an infinite alpha never makes NaN */
    tau[2 * i] = t0R == 0.0 ? 0.0 : a * t0R;
    tau[2 * i + 1] = t0L == 0.0 ? 0.0 : a * t0L;
    alpha[i] = a;
  }
  return 0;
}

TOCSIM_PLUGIN_EXPORT void tocsim_plugin_destroy(void* handle) { free(handle); }
