// Internal invariant checks. CRUSTFILL_DEBUG_ASSERT is compiled out unless the
// library is built with CRUSTFILL_DEBUG (Debug builds, or the CMake option
// CRUSTFILL_DEBUG_ASSERTS). Inputs are never checked with it: those are
// validated at the API edge and reported as a Result.
#pragma once

#if defined(CRUSTFILL_DEBUG) && CRUSTFILL_DEBUG
#include <cstdio>
#include <cstdlib>
#define CRUSTFILL_DEBUG_ASSERT(cond)                                          \
  do {                                                                        \
    if (!(cond)) {                                                            \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, \
                   #cond);                                                    \
      std::abort();                                                           \
    }                                                                         \
  } while (0)
#else
#define CRUSTFILL_DEBUG_ASSERT(cond) ((void)0)
#endif
