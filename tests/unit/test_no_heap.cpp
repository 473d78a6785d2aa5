// No heap in an evaluation. Every allocation function of the program is replaced by a counting
// one; the evaluations of every scene, method, dimension and scalar run with counting armed and
// must leave the count at zero. EIGEN_RUNTIME_NO_MALLOC additionally makes Eigen assert if it
// tried to allocate. The test first proves that the counters see an allocation.
#define DOCTEST_CONFIG_IMPLEMENT_WITH_MAIN
#include <doctest/doctest.h>

#include "example_scenes.hpp"

#include <atomic>
#include <cstdlib>
#include <new>
#include <random>

extern "C" void* __libc_malloc(std::size_t);
extern "C" void* __libc_calloc(std::size_t, std::size_t);
extern "C" void* __libc_realloc(void*, std::size_t);
extern "C" void __libc_free(void*);

namespace {
std::atomic<bool> g_armed{false};
std::atomic<long> g_allocations{0};
void note() {
  if (g_armed.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

extern "C" void* malloc(std::size_t n) {
  note();
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t a, std::size_t b) {
  note();
  return __libc_calloc(a, b);
}
extern "C" void* realloc(void* p, std::size_t n) {
  note();
  return __libc_realloc(p, n);
}
extern "C" void free(void* p) { __libc_free(p); }

void* operator new(std::size_t n) {
  note();
  if (void* p = __libc_malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { __libc_free(p); }
void operator delete[](void* p) noexcept { __libc_free(p); }
void operator delete(void* p, std::size_t) noexcept { __libc_free(p); }
void operator delete[](void* p, std::size_t) noexcept { __libc_free(p); }

namespace {

struct Armed {
  Armed() {
    g_allocations = 0;
    Eigen::internal::set_is_malloc_allowed(false);
    g_armed = true;
  }
  ~Armed() {
    g_armed = false;
    Eigen::internal::set_is_malloc_allowed(true);
  }
};

template <typename S, int D, int N>
double run(roam::Scene<S, D, N> s, int points) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-5, 5);
  double sum = 0;
  for (roam::Method m : {roam::Method::rotation, roam::Method::modulation, roam::Method::none}) {
    s.method = m;
    for (int i = 0; i < points; ++i) {
      roam::Vector<S, D> x;
      for (int j = 0; j < D; ++j) x[j] = S(u(rng));
      sum += double(roam::evaluate(s, x).velocity.norm());
    }
  }
  return sum;
}

}  // namespace

TEST_CASE("the counters see an allocation (so the next test can fail)") {
  long seen;
  {
    Armed armed;
    int* volatile p = new int(3);
    delete p;
    void* volatile q = std::malloc(16);
    std::free(q);
    seen = g_allocations;
  }
  CHECK(seen == 2);
}

TEST_CASE("evaluating every scene, method, dimension and scalar allocates nothing") {
  double sink = 0;
  long seen;
  {
    Armed armed;
    sink += run(roam_test::ellipse_box_2d<double>(), 2000);
    sink += run(roam_test::boundary_2d<double>(), 2000);
    sink += run(roam_test::wide_radius_2d<double>(), 2000);
    sink += run(roam_test::ellipse_box_2d<float>(), 2000);
    sink += run(roam_test::ellipsoid_3d<double>(), 1000);
    sink += run(roam_test::mixed_3d<double>(), 1000);
    sink += run(roam_test::hull_3d<float>(), 1000);
    seen = g_allocations;
  }
  CHECK(sink > 0);
  CHECK(seen == 0);
}
