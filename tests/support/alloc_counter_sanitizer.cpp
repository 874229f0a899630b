// The allocation counter of a sanitizer build (QUADARM_SANITIZE): AddressSanitizer owns malloc
// and free, so replacing them as alloc_counter.cpp does would hand its pointers to glibc (and
// glibc's to ASan). Instead the counter registers ASan's allocator hooks, which it calls on
// every allocation (malloc, calloc, realloc, aligned forms, operator new, and those of the
// uninstrumented libraries, whose malloc calls ASan intercepts), so allocationCount() counts the
// same events and the no-allocation tests keep their meaning under the sanitizer.
#include <atomic>
#include <cstddef>

#include "alloc_counter.h"

// The sanitizer runtime's public interface (sanitizer/allocator_interface.h, which GCC's
// libasan implements but Debian's GCC does not ship as a header).
extern "C" int __sanitizer_install_malloc_and_free_hooks(void (*malloc_hook)(const volatile void*,
                                                                             std::size_t),
                                                         void (*free_hook)(const volatile void*));

namespace {

std::atomic<std::size_t> g_allocations{0};

void onMalloc(const volatile void*, std::size_t) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
}
void onFree(const volatile void*) {}

// Installed before main: the tests measure differences, so what static initialisation
// allocated before this ran does not matter.
const int g_installed = __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);

}  // namespace

namespace quadarm::test {
std::size_t allocationCount() {
  (void)g_installed;
  return g_allocations.load(std::memory_order_relaxed);
}
}  // namespace quadarm::test
