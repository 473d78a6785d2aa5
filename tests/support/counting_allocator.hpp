// counting_allocator.hpp — replaces every allocation function of the program (malloc, calloc,
// realloc, operator new/new[]) with one that counts while armed, for the no-heap tests. Include
// it in exactly one translation unit of a program. It replaces malloc, as AddressSanitizer does:
// such programs belong to the release tier.
//
//   { roam_test::AllocationsArmed armed;  /* code under test */  seen = armed.count(); }
#ifndef ROAM_TESTS_SUPPORT_COUNTING_ALLOCATOR_HPP_INCLUDED
#define ROAM_TESTS_SUPPORT_COUNTING_ALLOCATOR_HPP_INCLUDED

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <new>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);

namespace roam_test {
inline std::atomic<bool> g_allocations_armed{false};
inline std::atomic<long> g_allocations{0};
inline void note_allocation() {
  if (g_allocations_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}

/// Counting from construction to destruction (not nested).
struct AllocationsArmed {
  AllocationsArmed() {
    g_allocations = 0;
    g_allocations_armed = true;
  }
  ~AllocationsArmed() { g_allocations_armed = false; }
  long count() const { return g_allocations.load(); }
  AllocationsArmed(const AllocationsArmed&) = delete;
  AllocationsArmed& operator=(const AllocationsArmed&) = delete;
};
/// One operator new and one malloc while armed: what the counters saw, 2 when they work. Each
/// no-heap test checks it first, so that its zero can fail.
inline long allocations_seen_by_probe() {
  AllocationsArmed armed;
  int* volatile p = new int(3);
  delete p;
  void* volatile q = std::malloc(16);
  std::free(q);
  return armed.count();
}
}  // namespace roam_test

extern "C" void* malloc(std::size_t n) {
  roam_test::note_allocation();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  roam_test::note_allocation();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  roam_test::note_allocation();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(std::size_t n) {
  roam_test::note_allocation();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

#endif  // ROAM_TESTS_SUPPORT_COUNTING_ALLOCATOR_HPP_INCLUDED
