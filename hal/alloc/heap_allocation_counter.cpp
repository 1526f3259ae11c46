#include "hal/alloc/heap_allocation_counter.hpp"

#include <cstdlib>
#include <new>

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t count, std::size_t size);
void* __libc_realloc(void* ptr, std::size_t size);
void* __libc_memalign(std::size_t alignment, std::size_t size);
void __libc_free(void* ptr);
}

#ifndef RMPWBC_SANITIZED
namespace {
// A plain thread_local counter: zero-initialised, no constructor, so touching it never allocates.
thread_local std::size_t g_allocations = 0;
}  // namespace

extern "C" {
void* malloc(std::size_t size) {
  ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t count, std::size_t size) {
  ++g_allocations;
  return __libc_calloc(count, size);
}
void* realloc(void* ptr, std::size_t size) {
  ++g_allocations;
  return __libc_realloc(ptr, size);
}
void free(void* ptr) { __libc_free(ptr); }
}

void* operator new(std::size_t size) {
  ++g_allocations;
  void* p = __libc_malloc(size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return __libc_malloc(size == 0 ? 1 : size);
}
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept { return operator new(size, tag); }
void* operator new(std::size_t size, std::align_val_t alignment) {
  ++g_allocations;
  void* p = __libc_memalign(static_cast<std::size_t>(alignment), size == 0 ? 1 : size);
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size, std::align_val_t alignment) { return operator new(size, alignment); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { __libc_free(p); }

#else
namespace {
// Under the sanitizers their allocator owns malloc; counting is unavailable and the tests that need it skip.
thread_local std::size_t g_allocations = 0;
}  // namespace
#endif

namespace rmpwbc::hal::alloc {

bool heapAllocationCountingAvailable() {
#ifdef RMPWBC_SANITIZED
  return false;
#else
  return true;
#endif
}

std::size_t threadHeapAllocations() { return g_allocations; }

}  // namespace rmpwbc::hal::alloc
