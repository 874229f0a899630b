// The allocation counter itself, in whichever form the build uses (malloc replacement, or the
// sanitizer's allocator hooks): it must see malloc, operator new and Eigen's allocations, or the
// no-allocation tests elsewhere would pass whatever the code does.
#include <gtest/gtest.h>

#include <cstdlib>
#include <memory>

#include <Eigen/Core>

#include "alloc_counter.h"

namespace {

// Stores through a volatile pointer, so the compiler cannot elide an allocation it can see unused.
void* volatile g_sink = nullptr;

TEST(AllocationCounterTest, SeesMallocNewAndEigen) {
  {
    quadarm::test::AllocationScope scope;
    void* p = std::malloc(64);
    g_sink = p;
    std::free(p);
    EXPECT_EQ(scope.allocations(), 1u);
  }
  {
    quadarm::test::AllocationScope scope;
    auto q = std::make_unique<double[]>(64);
    g_sink = q.get();
    EXPECT_EQ(scope.allocations(), 1u);
  }
  {
    quadarm::test::AllocationScope scope;
    Eigen::VectorXd v(1000);
    g_sink = v.data();
    EXPECT_EQ(scope.allocations(), 1u);
  }
}

}  // namespace
