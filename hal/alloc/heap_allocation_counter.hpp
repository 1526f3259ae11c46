// Heap allocations counted per thread, by interposing malloc/calloc/realloc and the global operator new family
// (heap_allocation_counter.cpp; linking the library is enough). Reading the count is a thread-local load: the
// robot's control thread reads its own count every tick and reports it, so "no allocation after start-up" is a
// number in `pat-ctl status`, not a hope. Unavailable (always 0) in sanitizer builds, whose allocator owns malloc.
#pragma once

#include <cstddef>

namespace rmpwbc::hal::alloc {

// False in sanitizer builds.
bool heapAllocationCountingAvailable();

// Allocations made on the calling thread since it started (never reset; take differences).
std::size_t threadHeapAllocations();

}  // namespace rmpwbc::hal::alloc
