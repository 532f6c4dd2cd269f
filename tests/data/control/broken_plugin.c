/* A deliberately broken plugin for tests/control/plugin_test.cpp, built once per failure mode:
 *   BROKEN_WRONG_ABI       reports ABI version TOCSIM_PLUGIN_ABI_VERSION + 1
 *   BROKEN_MISSING_SYMBOL  does not export tocsim_plugin_compute
 *   BROKEN_CREATE_FAILS    tocsim_plugin_create returns NULL
 *   BROKEN_COMPUTE_FAILS   zero torques, then status 7 from t = 0.01 s on
 *   BROKEN_HUGE_MESSAGE    asks for messages of TOCSIM_PLUGIN_MAX_MESSAGE + 1 doubles
 *   BROKEN_BAD_NAME        names itself with bytes that are not UTF-8
 * and, from t = 0.01 s on (tick 10 at dt 1 ms):
 *   BROKEN_INF_TORQUE      robot 1's right torque is +inf
 *   BROKEN_NAN_ALPHA       robot 1's alpha is NaN
 *   BROKEN_CRASHES         dereferences NULL (SIGSEGV)
 *   BROKEN_ABORTS          calls abort() (SIGABRT)
 *   BROKEN_HANGS           never returns
 *   BROKEN_EXITS           calls exit(1), taking the whole process with it */
#include <math.h>
#include <stdlib.h>

#include "control/tocsim_plugin.h"

typedef struct {
  int n;
} State;

TOCSIM_PLUGIN_EXPORT int tocsim_plugin_abi_version(void) {
#ifdef BROKEN_WRONG_ABI
  return TOCSIM_PLUGIN_ABI_VERSION + 1;
#else
  return TOCSIM_PLUGIN_ABI_VERSION;
#endif
}

TOCSIM_PLUGIN_EXPORT const char* tocsim_plugin_name(void) {
#ifdef BROKEN_BAD_NAME
  return "broken\xff\xfe"; /* not UTF-8: it would end up in summary.json */
#else
  return "broken";
#endif
}

TOCSIM_PLUGIN_EXPORT void* tocsim_plugin_create(const tocsim_plugin_setup* setup) {
  State* s;
#ifdef BROKEN_CREATE_FAILS
  (void)setup;
  return NULL;
#endif
  s = (State*)malloc(sizeof(State));
  if (s != NULL) s->n = setup->n;
  return s;
}

#ifndef BROKEN_MISSING_SYMBOL
TOCSIM_PLUGIN_EXPORT int tocsim_plugin_compute(void* handle, const tocsim_plugin_tick* tick,
                                               double* tau, double* alpha) {
  const State* s = (const State*)handle;
  int i;
  for (i = 0; i < s->n; ++i) {
    tau[2 * i] = tau[2 * i + 1] = 0.0;
    alpha[i] = 1.0;
  }
  if (tick->t < 0.0095) return 0;
#if defined(BROKEN_INF_TORQUE)
  if (s->n > 1) tau[2] = INFINITY;
#elif defined(BROKEN_NAN_ALPHA)
  if (s->n > 1) alpha[1] = NAN;
#elif defined(BROKEN_CRASHES)
  *(volatile int*)(size_t)tick->reserved = 1;
#elif defined(BROKEN_ABORTS)
  abort();
#elif defined(BROKEN_HANGS)
  for (;;) {
  }
#elif defined(BROKEN_COMPUTE_FAILS)
  return 7;
#elif defined(BROKEN_EXITS)
  exit(1); /* the whole process, without a word: a sweep task that leaves no run folder */
#endif
  return 0;
}
#endif

#ifdef BROKEN_HUGE_MESSAGE
TOCSIM_PLUGIN_EXPORT int tocsim_plugin_message_size(void* handle) {
  (void)handle;
  return TOCSIM_PLUGIN_MAX_MESSAGE + 1;
}
#endif

TOCSIM_PLUGIN_EXPORT void tocsim_plugin_destroy(void* handle) { free(handle); }
