#include "eigen_checks.h"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace quadarm::qp::test {
namespace {
std::atomic<std::size_t> g_forbidden{0};
}  // namespace

void eigenAssertionFailed(const char* condition, const char* file, int line) {
  if (std::strstr(condition, "heap allocation is forbidden") != nullptr) {
    g_forbidden.fetch_add(1, std::memory_order_relaxed);
    return;
  }
  std::fprintf(stderr, "%s:%d: Eigen assertion failed: %s\n", file, line, condition);
  std::abort();
}

std::size_t forbiddenEigenAllocations() {
  return g_forbidden.load(std::memory_order_relaxed);
}

}  // namespace quadarm::qp::test
