// Counts heap allocations made by this process, so tests can prove the control tick allocates nothing.
//
// The counter interposes malloc/calloc/realloc/free and the global operator new family (allocation_counter.cpp).
// Link `rmpwbc_test_support` into a test, then:
//
//   rmpwbc::test::AllocationScope scope;   // starts counting on this thread
//   controller.update(...);
//   EXPECT_EQ(scope.allocations(), 0);
//
// Tests that also build with EIGEN_RUNTIME_NO_MALLOC can additionally call
// Eigen::internal::set_is_malloc_allowed(false) around the region, which asserts inside Eigen itself.
#pragma once

#include <cstddef>

namespace rmpwbc::test {

// False in sanitizer builds, whose allocator cannot be interposed; tests then GTEST_SKIP.
bool allocationCountingAvailable();

// Allocations made on the calling thread since the process started (never reset; scopes take differences).
std::size_t threadAllocationCount();

class AllocationScope {
 public:
  AllocationScope();
  AllocationScope(const AllocationScope&) = delete;
  AllocationScope& operator=(const AllocationScope&) = delete;
  // Number of allocations on this thread since the scope was opened.
  [[nodiscard]] std::size_t allocations() const;

 private:
  std::size_t start_;
};

}  // namespace rmpwbc::test
