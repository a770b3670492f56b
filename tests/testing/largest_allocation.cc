#include "testing/largest_allocation.h"

#include <atomic>
#include <cstdlib>
#include <new>

// Replaces operator new and its array and nothrow forms, and every delete that frees
// what they return (under ASan, a form left to the sanitizer's runtime would free
// malloc'ed memory as new'ed: alloc-dealloc-mismatch). The aligned forms are left to
// the runtime, new and delete alike.
namespace {
std::atomic<bool> g_watching{false};
std::atomic<size_t> g_largest{0};
}  // namespace

void* operator new(size_t size) {
  if (g_watching.load(std::memory_order_relaxed)) {
    size_t seen = g_largest.load(std::memory_order_relaxed);
    while (size > seen && !g_largest.compare_exchange_weak(seen, size)) {
    }
  }
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void* operator new(size_t size, const std::nothrow_t&) noexcept {
  try {
    return operator new(size);
  } catch (const std::bad_alloc&) {
    return nullptr;
  }
}
void* operator new[](size_t size) { return operator new(size); }
void* operator new[](size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }

namespace cmaps::test {

size_t LargestAllocationDuring(const std::function<void()>& work) {
  g_largest.store(0);
  g_watching.store(true);
  work();
  g_watching.store(false);
  return g_largest.load();
}

}  // namespace cmaps::test
