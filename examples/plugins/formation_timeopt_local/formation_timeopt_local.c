/* SPDX-License-Identifier: Apache-2.0 */
/* formation-timeopt-local: the built-in `timeopt-local` law in a formation (ALGORITHM.md section 9)
 * re-implemented in plain C through revision 2 of the plugin ABI (tocsim_plugin.h). Instead of
 * taking the host's per-robot references (tick->q_ref), it plans them itself from what a robot
 * knows: the virtual leader and its own measured pose. Every tick, for each robot,
 *   1. its slot on the leader's rigid body (model::SlotOf),
 *   2. the Kanayama tracker with bounded corrections onto that slot (control::TrackSlot), giving
 *      the wheel-speed reference q_i*, and its rate (q_i*(k) - q_i*(k-1)) / dt (0 at t = 0),
 *   3. the consensus torque on the errors q_i - q_i*, scaled so the robot's busiest motor sits at
 *      tau_max, plus the unscaled feedforward C qdot_i* (FormationNominalTorques, WithFeedforward).
 * The operations are the host's, in the host's order, with the same libm functions, so its
 * trace equals the built-in law's byte for byte (tests/control/plugin_test.cpp). Without a
 * formation it refuses the world (create returns NULL). */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>

#include <tocsim/tocsim_plugin.h>

/* std::numbers::pi as a double */

typedef struct {
  int n;
  const int32_t* in_ptr;
  const int32_t* in_idx;
  const uint8_t* pinned;
  double c1, c2, tau_max, dt, gain, alpha_max;
  /* the tracker (ALGORITHM.md section 9) */
  const double* offsets;
  double r, b, bandwidth, damping, v_min, v_bound, w_bound;
  /* q_i* of this tick and the previous one (2n each), and whether a previous one exists */
  double* q_ref;
  double* q_ref_prev;
  int started;
} Law;

/* a slot: pose and motion of a point of the leader's rigid body, and its heading's cos and sin */
typedef struct {
  double x, y, yaw, v, omega, cos_yaw, sin_yaw;
} Slot;

/* slot s_i = p_L + R(yaw_L) d of a leader [x, y, yaw, v, omega] (model::SlotMotionOf, then
 * model::SlotAt) */
static Slot SlotOf(const double* leader, const double* d) {
  const double c = cos(leader[2]), s = sin(leader[2]);
  Slot slot;
  double vx, vy, heading, ch, sh;
  /* the slot's velocity in the leader frame, and its direction */
  vx = leader[3] - leader[4] * d[1];
  vy = leader[4] * d[0];
  slot.v = hypot(vx, vy);
  heading = slot.v > 0.0 ? atan2(vy, vx) : 0.0;
  ch = cos(heading);
  sh = sin(heading);
  slot.x = leader[0] + c * d[0] - s * d[1];
  slot.y = leader[1] + s * d[0] + c * d[1];
  slot.yaw = slot.v > 0.0 ? leader[2] + heading : leader[2];
  slot.omega = leader[4];
  slot.cos_yaw = c * ch - s * sh;
  slot.sin_yaw = s * ch + c * sh;
  return slot;
}

/* a smooth bound: x for small x, tending to +-1 (control::Saturate) */
static double Saturate(double x) { return x / sqrt(1.0 + x * x); }

/* the Kanayama tracker with bounded corrections: [wR*, wL*] onto `slot` from the measured pose
 * [x, y, yaw] (control::TrackSlot) */
static void TrackSlot(const Law* f, const Slot* slot, const double* pose, double* q_ref) {
  /* the slot in the robot's frame, and the heading error through its cos and sin */
  const double c = cos(pose[2]), s = sin(pose[2]);
  const double dx = slot->x - pose[0], dy = slot->y - pose[1];
  const double e_x = c * dx + s * dy;
  const double e_y = -s * dx + c * dy;
  const double cos_e = slot->cos_yaw * c + slot->sin_yaw * s;
  const double sin_e = slot->sin_yaw * c - slot->cos_yaw * s;
  /* gains from one bandwidth and damping, on a slot speed floored at v_min (std::max's order) */
  const double v = slot->v < f->v_min ? f->v_min : slot->v;
  const double k_x = 2.0 * f->damping * f->bandwidth;
  const double k_yaw = 2.0 * f->damping * f->bandwidth / v;
  const double k_y = f->bandwidth * f->bandwidth / (v * v);
  /* corrections bounded smoothly by what the torque can deliver */
  const double v_c = slot->v * cos_e + f->v_bound * Saturate(k_x * e_x / f->v_bound);
  const double w_c =
      slot->omega + f->w_bound * Saturate(slot->v * (k_y * e_y + k_yaw * sin_e) / f->w_bound);
  q_ref[0] = (v_c + f->b * w_c) / f->r;
  q_ref[1] = (v_c - f->b * w_c) / f->r;
}

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_abi_version(void) { return TOCSIM_PLUGIN_ABI_VERSION; }

TOCSIM_PLUGIN_EXPORT const char* tocsim_plugin_name(void) { return "formation-timeopt-local"; }

TOCSIM_PLUGIN_EXPORT void* tocsim_plugin_create(const tocsim_plugin_setup* setup) {
  Law* law;
  /* every field this plugin reads must be there (revision 2), and a formation to hold */
  if (setup->struct_size < offsetof(tocsim_plugin_setup, w_bound) + sizeof(double)) return NULL;
  if (setup->n < 1 || !(setup->tau_max > 0.0) || !(setup->alpha_max > 0.0)) return NULL;
  if (!setup->has_formation || setup->offsets == NULL) return NULL;
  law = (Law*)calloc(1, sizeof(Law));
  if (law == NULL) return NULL;
  law->q_ref = (double*)calloc(4 * (size_t)setup->n, sizeof(double));
  if (law->q_ref == NULL) {
    free(law);
    return NULL;
  }
  law->q_ref_prev = law->q_ref + 2 * setup->n;
  law->n = setup->n;
  law->in_ptr = setup->in_ptr;
  law->in_idx = setup->in_idx;
  law->pinned = setup->pinned;
  law->c1 = setup->c1;
  law->c2 = setup->c2;
  law->tau_max = setup->tau_max;
  law->dt = setup->dt;
  law->gain = setup->gain;
  law->alpha_max = setup->alpha_max;
  law->offsets = setup->offsets;
  law->r = setup->r;
  law->b = setup->b;
  law->bandwidth = setup->bandwidth;
  law->damping = setup->damping;
  law->v_min = setup->v_min;
  law->v_bound = setup->v_bound;
  law->w_bound = setup->w_bound;
  law->started = 0;
  return law;
}

/* the plan: every robot's q_i* from the leader and its measured pose */
static void Plan(Law* law, const tocsim_plugin_tick* tick) {
  int i;
  for (i = 0; i < law->n; ++i) {
    const Slot slot = SlotOf(tick->leader, law->offsets + 2 * i);
    TrackSlot(law, &slot, tick->pose + 3 * i, law->q_ref + 2 * i);
  }
}

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_compute(void* handle, const tocsim_plugin_tick* tick,
                                               double* tau, double* alpha) {
  Law* law = (Law*)handle;
  const double* q = tick->q;
  const double* q_ref = law->q_ref;
  int i, k;
  /* the revision-2 fields must be there, and the leader known */
  if (tick->struct_size < offsetof(tocsim_plugin_tick, leader) + 5 * sizeof(double)) return 2;
  if (tick->pose == NULL || isnan(tick->leader[0])) return 3;
  Plan(law, tick);
  for (i = 0; i < law->n; ++i) {
    const double qR = q[2 * i], qL = q[2 * i + 1];
    const double eR = qR - q_ref[2 * i], eL = qL - q_ref[2 * i + 1];
    double sR = 0.0, sL = 0.0, uR, uL, t0R, t0L, qdR, qdL, peak, a;
    /* the rate of this robot's reference: 0 at the first tick */
    qdR = law->started ? (q_ref[2 * i] - law->q_ref_prev[2 * i]) / law->dt : 0.0;
    qdL = law->started ? (q_ref[2 * i + 1] - law->q_ref_prev[2 * i + 1]) / law->dt : 0.0;
    /* pinning term p_i e_i with e_i = q_i - q_i*, then the neighbour terms sum (e_i - e_j) */
    if (law->pinned[i]) {
      sR = eR;
      sL = eL;
    }
    for (k = law->in_ptr[i]; k < law->in_ptr[i + 1]; ++k) {
      const int j = law->in_idx[k];
      sR += eR - (q[2 * j] - q_ref[2 * j]);
      sL += eL - (q[2 * j + 1] - q_ref[2 * j + 1]);
    }
    /* nominal torques C (-k s), no feedforward in them */
    uR = -law->gain * sR;
    uL = -law->gain * sL;
    t0R = law->c1 * uR + law->c2 * uL;
    t0L = law->c2 * uR + law->c1 * uL;
    /* this robot's busiest motor sits at tau_max, alpha capped; alpha_max when idle */
    peak = fmax(fabs(t0R), fabs(t0L));
    a = peak > 0.0 ? fmin(law->tau_max / peak, law->alpha_max) : law->alpha_max;
    /* the feedforward C qdot_i* enters unscaled; alpha tau0 is exactly zero where tau0 is */
    tau[2 * i] = (law->c1 * qdR + law->c2 * qdL) + (t0R == 0.0 ? 0.0 : a * t0R);
    tau[2 * i + 1] = (law->c2 * qdR + law->c1 * qdL) + (t0L == 0.0 ? 0.0 : a * t0L);
    alpha[i] = a;
  }
  /* this tick's references are the next tick's previous ones */
  for (i = 0; i < 2 * law->n; ++i) law->q_ref_prev[i] = law->q_ref[i];
  law->started = 1;
  return 0;
}

TOCSIM_PLUGIN_EXPORT void tocsim_plugin_destroy(void* handle) {
  Law* law = (Law*)handle;
  free(law->q_ref);
  free(law);
}
