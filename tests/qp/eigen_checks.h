#pragma once
// Force-included (compiler option -include) into the checked build of the qp sources and into
// qp_tests, before any Eigen header. With EIGEN_RUNTIME_NO_MALLOC, Eigen asserts on every heap
// allocation made while Eigen::internal::set_is_malloc_allowed(false) is in force; this header
// turns that assertion into a counter the tests read, and keeps every other Eigen assertion fatal
// (in Release builds too), so the tests also run with Eigen's bounds checks.
#include <cstddef>

namespace quadarm::qp::test {

// Called by eigen_assert on failure: counts forbidden allocations, aborts on anything else.
void eigenAssertionFailed(const char* condition, const char* file, int line);
// Heap allocations Eigen made while they were forbidden, since the program started.
std::size_t forbiddenEigenAllocations();

}  // namespace quadarm::qp::test

#define eigen_assert(x) \
  ((x) ? static_cast<void>(0) : ::quadarm::qp::test::eigenAssertionFailed(#x, __FILE__, __LINE__))
