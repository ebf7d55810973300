// Global operator new replaced by a counting one, for the tests that check that the control-loop
// step never allocates (no_alloc_check.hpp).
#include <atomic>
#include <cstdlib>
#include <new>

namespace eacik_test {
extern std::atomic<long> g_allocations;
}

std::atomic<long> eacik_test::g_allocations{0};

// The replacement operator new is malloc-based, so its operator delete is free-based; GCC cannot
// see that they are a pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

// Every non-aligned form is replaced, the nothrow ones included. Without a sanitizer, libstdc++'s
// nothrow forms call the replaced throwing ones anyway; under AddressSanitizer every form not
// replaced here is the sanitizer's own, and a block from its nothrow new (as
// std::get_temporary_buffer takes) freed by the free()-based delete below would be reported as an
// allocation-deallocation mismatch. The aligned (std::align_val_t) forms are left alone, a
// matched set from libstdc++ or the sanitizer, and are not counted: without AVX no Eigen type is
// aligned beyond the default 16 bytes, so nothing in eacik asks for them.

void* operator new(std::size_t size) {
  ++eacik_test::g_allocations;
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t size) {
  return operator new(size);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++eacik_test::g_allocations;
  return std::malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
void operator delete[](void* p, const std::nothrow_t&) noexcept {
  std::free(p);
}
