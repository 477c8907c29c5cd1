// No heap allocation inside a simulation step: malloc is interposed (this executable's
// definitions take precedence over libc's for every shared object, libfzlmi included), and the
// number of allocations of a run must not depend on the number of steps.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include "fzlmi/io/config.hpp"
#include "fzlmi/io/scenario_config.hpp"
#include "fzlmi/sim/metrics.hpp"
#include "fzlmi/sim/scenario.hpp"
#include "fzlmi/sim/simulator.hpp"

// AddressSanitizer owns malloc: interposing it there would bypass ASan, so the check is a
// plain-build test only.
// (__SANITIZE_ADDRESS__ is gcc's flag, __has_feature(address_sanitizer) clang's.)
#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define FZLMI_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__) || defined(FZLMI_ASAN)
#define FZLMI_COUNT_MALLOC 0
#else
#define FZLMI_COUNT_MALLOC 1
#endif

namespace {
std::atomic<long long> g_count{0};
}

#if FZLMI_COUNT_MALLOC
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void __libc_free(void*);
}

extern "C" {
void* malloc(std::size_t n) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t al, std::size_t n) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(al, n);
}
int posix_memalign(void** out, std::size_t al, std::size_t n) {
  g_count.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(al, n);
  return *out ? 0 : 12;
}
void free(void* p) { __libc_free(p); }
}
#endif

namespace fzlmi::sim {
namespace {

long long AllocationsOfARun(double t_end, IntegratorKind integrator, bool with_metrics) {
  auto cfg = io::Config::Load(std::string(FZLMI_SOURCE_DIR) + "/data/two_link_paper.yaml");
  auto sc = io::ReadScenario(cfg);
  sc.simulation.reference.kind = Reference::Kind::kTracking;
  sc.simulation.uncertainty = robot::UncertaintySelection::kBoth;
  sc.simulation.options.t_end = t_end;
  sc.simulation.options.integrator = integrator;
  auto built = BuildScenario(sc);
  RunMetrics<2> metrics(2, t_end / 2, 1.0);
  std::vector<SampleObserver<2>*> observers;
  if (with_metrics) observers.push_back(&metrics);
  const long long before = g_count.load();
  const auto sum = Simulate<2>(*built.loop, built.y0, sc.simulation.options, observers);
  const long long after = g_count.load();
  EXPECT_EQ(sum.termination, Termination::kCompleted);
  return after - before;
}

class Allocation : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!FZLMI_COUNT_MALLOC) GTEST_SKIP() << "malloc is not interposed under AddressSanitizer";
  }
};

TEST_F(Allocation, TheCounterSeesEigenAllocations) {
  const long long before = g_count.load();
  Eigen::VectorXd v(1000);
  v.setZero();
  EXPECT_GT(g_count.load(), before);
}

TEST_F(Allocation, Rk4StepsAllocateNothing) {
  const long long short_run = AllocationsOfARun(0.01, IntegratorKind::kRk4, false);   // 100 steps
  const long long long_run = AllocationsOfARun(0.5, IntegratorKind::kRk4, false);     // 5000 steps
  EXPECT_EQ(short_run, long_run);
  EXPECT_LT(long_run, 20);  // the integrator's workspace, once
  EXPECT_EQ(AllocationsOfARun(0.01, IntegratorKind::kRk4, true), AllocationsOfARun(0.5, IntegratorKind::kRk4, true));
}

TEST_F(Allocation, Dopri5StepsAllocateNothing) {
  EXPECT_EQ(AllocationsOfARun(0.02, IntegratorKind::kDopri5, true), AllocationsOfARun(0.5, IntegratorKind::kDopri5, true));
}

}  // namespace
}  // namespace fzlmi::sim
