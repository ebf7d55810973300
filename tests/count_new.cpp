// Heap allocations counted, for the tests that check that the control-loop step never allocates
// (no_alloc_check.hpp): every global operator new, and every malloc, calloc, realloc,
// posix_memalign and aligned_alloc called from code linked into the test program (Eigen allocates
// with malloc). The C functions are counted through the linker's --wrap (tests/CMakeLists.txt),
// which redirects the calls in the program's own objects and in the static eacik library to the
// __wrap_ functions below; the real allocator (glibc's, or a sanitizer's) does the work.
#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

namespace eacik_test {
extern std::atomic<long> g_allocations;
}

std::atomic<long> eacik_test::g_allocations{0};

extern "C" {
void* __real_malloc(std::size_t size);
void* __real_calloc(std::size_t count, std::size_t size);
void* __real_realloc(void* p, std::size_t size);
int __real_posix_memalign(void** p, std::size_t alignment, std::size_t size);
void* __real_aligned_alloc(std::size_t alignment, std::size_t size);

void* __wrap_malloc(std::size_t size) {
  ++eacik_test::g_allocations;
  return __real_malloc(size);
}
void* __wrap_calloc(std::size_t count, std::size_t size) {
  ++eacik_test::g_allocations;
  return __real_calloc(count, size);
}
void* __wrap_realloc(void* p, std::size_t size) {
  ++eacik_test::g_allocations;
  return __real_realloc(p, size);
}
int __wrap_posix_memalign(void** p, std::size_t alignment, std::size_t size) {
  ++eacik_test::g_allocations;
  return __real_posix_memalign(p, alignment, size);
}
void* __wrap_aligned_alloc(std::size_t alignment, std::size_t size) {
  ++eacik_test::g_allocations;
  return __real_aligned_alloc(alignment, size);
}
}

// The replacement operator new is malloc-based, so its operator delete is free-based; GCC cannot
// see that they are a pair.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"

// Every non-aligned form is replaced, the nothrow ones included. Without a sanitizer, libstdc++'s
// nothrow forms call the replaced throwing ones anyway; under AddressSanitizer every form not
// replaced here is the sanitizer's own, and a block from its nothrow new (as
// std::get_temporary_buffer takes) freed by the free()-based delete below would be reported as an
// allocation-deallocation mismatch. The aligned (std::align_val_t) forms are left alone, a
// matched set from libstdc++ or the sanitizer, and are not counted: without AVX no Eigen type is
// aligned beyond the default 16 bytes, so nothing in eacik asks for them. The malloc calls below
// go to __real_malloc: counted once, as a new.

void* operator new(std::size_t size) {
  ++eacik_test::g_allocations;
  if (void* p = __real_malloc(size == 0 ? 1 : size)) return p;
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
  return __real_malloc(size == 0 ? 1 : size);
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
