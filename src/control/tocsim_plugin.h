/* SPDX-License-Identifier: Apache-2.0 */
/* The tocsim controller plugin ABI: a control law in a shared library, loaded by
 * `controller: {plugin: path/to/libmylaw.so}` in a world file (ALGORITHM.md section 4 for the
 * laws).
 *
 * Plain C (C99 or C++), no tocsim headers, no Eigen: a plugin includes only this file. Units are
 * SI.
 *
 * A plugin exports five functions with C linkage (see the bottom of this file). The host:
 *   1. dlopen()s the library and resolves all five symbols (a missing one rejects the library);
 *   2. calls tocsim_plugin_abi_version() and rejects the library unless it equals the host's
 *      TOCSIM_PLUGIN_ABI_VERSION;
 *   3. calls tocsim_plugin_create() once with the run's setup (NULL rejects the library);
 *   4. calls tocsim_plugin_compute() once per control tick, in tick order, from one thread;
 *   5. calls tocsim_plugin_destroy() once, then dlclose()s the library.
 *
 * Evolution. The version changes only when a field changes meaning or moves. New fields are only
 * ever appended to the structs, and every struct starts with struct_size (bytes, as the host built
 * it): a plugin reads a field only when struct_size covers it, so a newer host still runs an older
 * plugin, and a plugin can require a minimum size by returning NULL from create.
 *
 * Messages (revision 1, ALGORITHM.md section 8). A law that talks exports a sixth, optional
 * function, tocsim_plugin_message_size(); the host calls it once after create and, when it returns
 * m > 0, gives every tick an inbox and an outbox (the fields after qdot_r in tocsim_plugin_tick,
 * present when tick->struct_size covers them). What robot i writes to its outbox at tick k reaches
 * its out-neighbours' inboxes at tick k + 1; nothing else is shared. A plugin without the function
 * (every plugin built before revision 1) sends nothing and runs as before.
 *
 * Poses and formations (revision 2, ALGORITHM.md section 9). Every tick also carries the measured
 * pose of every robot and, in a world with a `formation` block, each robot's own wheel-speed
 * reference q_i* from the shared plan, its rate and the virtual leader (the fields after outbox in
 * tocsim_plugin_tick). The setup carries what a plugin needs to run the same slot geometry and
 * Kanayama tracker itself (the fields after alpha_max in tocsim_plugin_setup). A plugin built
 * before revision 2 never reads them and runs exactly as before.
 *
 * The gyro (revision 3). Every tick also carries each robot's chassis pitch rate (the field after
 * leader in tocsim_plugin_tick), what a gyro on the chassis reads: on a rigid-body engine a robot
 * whose caster lifts pitches, and its wheel encoders, which turn with the chassis, then read the
 * chassis's rotation as well as the wheels' (ALGORITHM.md section 8, step 4). A plugin built
 * before revision 3 never reads it and runs exactly as before.
 *
 * Heterogeneous teams (revision 4, README "Heterogeneous teams"). In a world whose robots differ
 * (robots[].mass_scale, wheel_radius_scale, tau_max), the setup also carries each robot's own c1,
 * c2 and tau_max (the fields after w_bound in tocsim_plugin_setup); the c1, c2 and tau_max above
 * stay the URDF's robot's. When wheel radii differ, q, q_ref and qdot_ref are each robot's wheel
 * speeds times r_i / r (the speeds wheels of the radius r above would turn at at the same body
 * velocity), and robot_c1, robot_c2 are robot i's divided by r_i / r, so tau = C_i qdot holds in
 * those speeds; pitch_rate is not normalised (a law that adds it to the wheel speeds scales it
 * by r_i / r first). A plugin built before revision 4 sees the URDF's robot for every robot; the
 * host still clamps each robot to its own tau_max.
 *
 * The setup struct itself is valid only during create (copy what you need); the arrays it points
 * to stay valid until destroy returns. A tick and its arrays are valid only during that compute
 * call. The plugin owns nothing the host passes in. The torques the plugin returns are
 * clamped by the host to +-tau_max, and a NaN or infinite torque stops the run. */
#ifndef TOCSIM_CONTROL_TOCSIM_PLUGIN_H_
#define TOCSIM_CONTROL_TOCSIM_PLUGIN_H_

#include <stdint.h>

/* The ABI this header describes. */
#define TOCSIM_PLUGIN_ABI_VERSION 1
/* Append-only additions within version 1: 1 = messages between robots, 2 = poses and the
 * formation (the plan's per-robot references, the virtual leader and the tracker's parameters),
 * 3 = the chassis gyros' pitch rates, 4 = each robot's own c1, c2 and tau_max. */
#define TOCSIM_PLUGIN_ABI_REVISION 4
/* The most doubles in one robot's message. */
#define TOCSIM_PLUGIN_MAX_MESSAGE 64

#if defined(_WIN32)
#define TOCSIM_PLUGIN_EXPORT __declspec(dllexport)
#else
#define TOCSIM_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
extern "C" {
#endif

/* Fixed for a run: the team, its communication graph and the law's parameters. */
typedef struct tocsim_plugin_setup {
  uint32_t struct_size; /* sizeof(tocsim_plugin_setup) as the host built it (bytes) */
  uint32_t abi_version; /* the host's TOCSIM_PLUGIN_ABI_VERSION */
  int32_t n;            /* number of robots, >= 1; robots are numbered 0 .. n-1 */
  /* The graph as compressed sparse rows of in-neighbours (ALGORITHM.md section 2): robot i
   * receives the wheel speeds of in_idx[in_ptr[i]] .. in_idx[in_ptr[i+1]-1], ascending, never i. */
  const int32_t* in_ptr; /* n + 1 offsets into in_idx; in_ptr[0] = 0 */
  const int32_t* in_idx; /* in_ptr[n] robot indices */
  const uint8_t* pinned; /* n flags: 1 when robot i sees the reference (p_i = 1), else 0 */
  /* The model the law believes: tau = C qdot with C = [[c1, c2], [c2, c1]] (paper eq. 10). */
  double c1;        /* kg m^2; includes the wheel spin inertia when the world asks for it */
  double c2;        /* kg m^2 */
  double tau_max;   /* per-wheel torque limit (N m), > 0 */
  double dt;        /* control tick (s), > 0; the torque is held over each tick */
  double gain;      /* k of eq. 20 (1/s), > 0, already resolved from "auto" */
  double alpha_max; /* cap on the saturating gain alpha (dimensionless), > 0; may be +inf */
  /* revision 2: the formation (read only when struct_size covers them). Without a `formation`
   * block has_formation is 0, offsets is NULL and the doubles below are NaN. With one, they are
   * the resolved values the host's own tracker uses (ALGORITHM.md section 9): slot i is the point
   * p_L + R(yaw_L) d_i of the leader's rigid body, and the tracker steers robot i onto it. */
  int32_t has_formation; /* 1 with a `formation` block, else 0 */
  uint32_t reserved2;    /* 0 */
  /* 2n doubles: the offset d_i = [forward, left] of robot i's slot in the leader's frame (m), at
   * 2i, 2i+1 */
  const double* offsets;
  /* the wheels: v = r (wR + wL) / 2 and omega = r (wR - wL) / (2 b) */
  double r;         /* wheel radius (m) */
  double b;         /* HALF the wheel separation (m) */
  double bandwidth; /* w_n of the tracker (1/s), > 0, already resolved from "auto" */
  double damping;   /* zeta of the tracker (dimensionless), > 0 */
  double v_min;     /* floor on the slot speed in the tracker's gains (m/s), > 0 */
  double v_bound;   /* bound on the tracker's forward correction (m/s), > 0 */
  double w_bound;   /* bound on the tracker's turn-rate correction (rad/s), > 0 */
  /* revision 4: a heterogeneous team (read only when struct_size covers them). n doubles each,
   * robot i's at i; all NULL when every robot is the one c1, c2 and tau_max above describe. */
  const double* robot_c1;      /* kg m^2, in the speeds the plugin sees (see the file's top) */
  const double* robot_c2;      /* kg m^2 */
  const double* robot_tau_max; /* N m, > 0: the host clamps robot i's torques to it */
} tocsim_plugin_setup;

/* What the plugin sees at one control tick. */
typedef struct tocsim_plugin_tick {
  uint32_t struct_size; /* sizeof(tocsim_plugin_tick) as the host built it (bytes) */
  uint32_t reserved;    /* 0 */
  double t;             /* time of this tick (s), from 0 in steps of dt */
  const double* q;      /* 2n measured wheel speeds (rad/s), noise included: wR0, wL0, wR1, ... */
  double q_r[2];        /* reference wheel speeds [wR, wL] (rad/s) */
  double qdot_r[2];     /* reference wheel accelerations [wR, wL] (rad/s^2) */
  /* revision 1: messages (read only when struct_size covers them; NULL and 0 when the plugin
   * declared no messages). */
  int32_t message_size; /* m: doubles per message, as tocsim_plugin_message_size returned */
  uint32_t reserved1;   /* 0 */
  /* in_ptr[n] * m doubles: at (in_ptr[i] + s) * m, what in_idx[in_ptr[i] + s] sent to robot i at
   * the previous tick; NaN where nothing was sent (always at t = 0). */
  const double* inbox;
  /* n * m doubles, NaN-filled: robot i writes its message for this tick at i * m. */
  double* outbox;
  /* revision 2: poses and the formation (read only when struct_size covers them). */
  /* 3n doubles, always given: the measured pose of robot i (the true pose plus noise.pose_std) in
   * the world frame at 3i: x (m), y (m), yaw (rad). */
  const double* pose;
  /* With a formation, 2n doubles each (else NULL): robot i's own wheel-speed reference
   * q_i* = [wR*, wL*] (rad/s) from the shared plan at 2i, and its rate qdot_i* (rad/s^2),
   * (q_i*(k) - q_i*(k-1)) / dt, 0 at t = 0. A formation law tracks these instead of q_r. */
  const double* q_ref;
  const double* qdot_ref;
  /* The virtual leader at this tick: x (m), y (m), yaw (rad) in the world frame, then the
   * reference twist in force v (m/s) and omega (rad/s); all NaN without a formation. */
  double leader[5];
  /* revision 3: the gyros (read only when struct_size covers it). n doubles: robot i's chassis
   * pitch rate (rad/s, > 0 as the nose goes down: the base's angular velocity about its own
   * lateral axis) at i, without noise; 0 on the ideal model, whose robots cannot pitch. */
  const double* pitch_rate;
} tocsim_plugin_tick;

/* Returns TOCSIM_PLUGIN_ABI_VERSION as the plugin was compiled against. */
TOCSIM_PLUGIN_EXPORT int tocsim_plugin_abi_version(void);

/* The law's name as the summary spells it (a static NUL-terminated string, such as
 * "timeopt-local-c"). */
TOCSIM_PLUGIN_EXPORT const char* tocsim_plugin_name(void);

/* Makes one controller for the run described by `setup` (never NULL). Returns an opaque handle,
 * or NULL when the plugin cannot run this setup (the host then rejects the world). The plugin may
 * keep the graph pointers (in_ptr, in_idx, pinned) until destroy, not `setup` itself. */
TOCSIM_PLUGIN_EXPORT void* tocsim_plugin_create(const tocsim_plugin_setup* setup);

/* One control tick: writes 2n wheel torques (N m) to `tau` in the order of tick->q
 * (tauR0, tauL0, tauR1, ...) and n gains to `alpha` (dimensionless, logged in the trace; write 1
 * for a law without one). Returns 0 on success; any other value stops the run with an internal
 * error naming the status. */
TOCSIM_PLUGIN_EXPORT int tocsim_plugin_compute(void* handle, const tocsim_plugin_tick* tick,
                                               double* tau, double* alpha);

/* Frees what create made. Called exactly once per successful create. */
TOCSIM_PLUGIN_EXPORT void tocsim_plugin_destroy(void* handle);

/* Optional (revision 1): the doubles in each robot's message, 0 .. TOCSIM_PLUGIN_MAX_MESSAGE, fixed
 * for the run; called once after create. Missing: 0, no messages. Out of range: the host rejects
 * the library. */
TOCSIM_PLUGIN_EXPORT int tocsim_plugin_message_size(void* handle);

/* The same functions as pointer types, for the host. */
typedef int (*tocsim_plugin_abi_version_fn)(void);
typedef const char* (*tocsim_plugin_name_fn)(void);
typedef void* (*tocsim_plugin_create_fn)(const tocsim_plugin_setup*);
typedef int (*tocsim_plugin_compute_fn)(void*, const tocsim_plugin_tick*, double*, double*);
typedef void (*tocsim_plugin_destroy_fn)(void*);
typedef int (*tocsim_plugin_message_size_fn)(void*);

#ifdef __cplusplus
} /* extern "C" */
#endif

#endif /* TOCSIM_CONTROL_TOCSIM_PLUGIN_H_ */
