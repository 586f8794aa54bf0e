#pragma once
// agrl::base: always-on invariant checks for every module. A failed check
// is a bug in agrl, not bad user input: it prints the condition, the place
// and a message, then aborts.

#include <cstdio>
#include <cstdlib>

#define AGRL_CHECK(cond, msg)                                                                    \
  do {                                                                                           \
    if (!(cond)) [[unlikely]] {                                                                  \
      std::fprintf(stderr, "%s:%d: internal check failed: %s (%s)\n", __FILE__, __LINE__, #cond, \
                   msg);                                                                         \
      std::abort();                                                                              \
    }                                                                                            \
  } while (0)
