#pragma once
// Counts malloc calls (Eigen's matrices and operator new both end there on glibc) while enabled, to
// show that a real-time path allocates nothing. Include in exactly one source file of a test binary:
// it defines malloc. Not under AddressSanitizer, which owns malloc (CDHM_COUNT_MALLOC is then not
// defined and the tests that need it skip).

#include <atomic>
#include <cstddef>

#if defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__)
#define CDHM_COUNT_MALLOC 1
extern "C" void* __libc_malloc(std::size_t size);
namespace {
std::atomic<bool> g_count_malloc{false};
std::atomic<long> g_mallocs{0};
}  // namespace
extern "C" void* malloc(std::size_t size) {
  if (g_count_malloc.load(std::memory_order_relaxed)) ++g_mallocs;
  return __libc_malloc(size);
}
#endif
