#include "test/support/allocation_counter.hpp"

#include "hal/alloc/heap_allocation_counter.hpp"

// The interposer itself lives in hal/alloc (the robot program counts its control thread's allocations too).
namespace rmpwbc::test {

bool allocationCountingAvailable() { return hal::alloc::heapAllocationCountingAvailable(); }

std::size_t threadAllocationCount() { return hal::alloc::threadHeapAllocations(); }

AllocationScope::AllocationScope() : start_(hal::alloc::threadHeapAllocations()) {}

std::size_t AllocationScope::allocations() const { return hal::alloc::threadHeapAllocations() - start_; }

}  // namespace rmpwbc::test
