// A property a fuzz target asserts: on failure it prints what broke and aborts, which libFuzzer
// and the replay driver both report as a crash with the input saved.
#pragma once

#include <cstdio>
#include <cstdlib>

#define AQUAVIS_FUZZ_CHECK(cond, ...)                                                           \
  do {                                                                                          \
    if (!(cond)) {                                                                              \
      std::fprintf(stderr, "fuzz property failed at %s:%d: %s\n  ", __FILE__, __LINE__, #cond); \
      std::fprintf(stderr, __VA_ARGS__);                                                        \
      std::fprintf(stderr, "\n");                                                               \
      std::abort();                                                                             \
    }                                                                                           \
  } while (0)
