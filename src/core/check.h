#pragma once
/// \file Invariant checks for programmer errors (never for user input, which gets a Diagnostic).

#include <cstdio>
#include <cstdlib>

/// Always-on invariant: prints the failed condition with its location and aborts.
#define TOCSIM_CHECK(cond)                                                                  \
  do {                                                                                      \
    if (!(cond)) {                                                                          \
      std::fprintf(stderr, "%s:%d: internal error: check failed: %s\n", __FILE__, __LINE__, \
                   #cond);                                                                  \
      std::abort();                                                                         \
    }                                                                                       \
  } while (0)

#ifndef NDEBUG
#define TOCSIM_DCHECK(cond) TOCSIM_CHECK(cond)
#else
#define TOCSIM_DCHECK(cond) \
  do {                      \
  } while (0)
#endif
