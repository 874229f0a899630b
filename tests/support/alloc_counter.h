#pragma once
// Counts every heap allocation (malloc and friends, hence also operator new, Eigen and MuJoCo),
// so tests can prove that a hot path
// (a control tick, a QP solve) allocates nothing after setup. Link quadarm_test_support into the
// test binary; the replacement allocator lives in alloc_counter.cpp.
#include <cstddef>

namespace quadarm::test {

// Number of calls to the global operator new (all forms) since the program started.
std::size_t allocationCount();

// Counts allocations made during the lifetime of the scope.
class AllocationScope {
 public:
  AllocationScope() : start_(allocationCount()) {}
  std::size_t allocations() const { return allocationCount() - start_; }

 private:
  std::size_t start_;
};

}  // namespace quadarm::test
