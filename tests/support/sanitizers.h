#pragma once
// What the tests do differently under AddressSanitizer + UBSan (the sanitize preset), where code
// runs 5-10x slower than in the default preset and CI runs both on 2 cores (docs/reliability.md,
// "CI time"). The sanitizers look for memory errors and undefined behaviour in the code a test
// reaches; a property test's first tenth of its random inputs reaches the same code as the whole,
// and the default preset runs the whole, with every assertion, on every CI run.
#include <gtest/gtest.h>

namespace cdhm::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif

// A random-input count: `full` in the default preset, `full / divisor` under the sanitizers.
constexpr long sanitizedCount(long full, long divisor = 10) { return kSanitized ? full / divisor : full; }

}  // namespace cdhm::test

// A long simulation whose code a shorter test runs under the sanitizers: skipped there, run by the
// default preset. Say in the test why.
#define CDHM_DEFAULT_PRESET_ONLY()                                              \
  do {                                                                          \
    if (::cdhm::test::kSanitized) GTEST_SKIP() << "run by the default preset";  \
  } while (0)
