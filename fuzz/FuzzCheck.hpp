#pragma once
#include <cstdio>
#include <cstdlib>

/// An invariant of a fuzz target. Unlike assert() it stays on in release
/// builds (the gcc replay tests are RelWithDebInfo, so NDEBUG is set), and it
/// aborts, which libFuzzer and CTest both report as a crash.
#define FUZZ_CHECK(cond, what)                                                                     \
  do {                                                                                             \
    if (!(cond)) {                                                                                 \
      std::fprintf(stderr, "%s:%d: invariant failed: %s (%s)\n", __FILE__, __LINE__, #cond, what); \
      std::abort();                                                                                \
    }                                                                                              \
  } while (false)
