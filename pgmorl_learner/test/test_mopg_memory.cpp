// batchBytesPerStep (the estimate behind learner_node's ~max_batch_mib) against the measured peak
// heap of a real in-process learner iteration. The allocator is interposed in this executable
// only, counting live and peak bytes of every malloc-family block (std::vector and Eigen alike).
#include <gtest/gtest.h>
#include <malloc.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>

#include "pgmorl/policy_state.h"
#include "pgmorl_learner/mopg.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

extern "C" {
void* __libc_malloc(size_t n);
void __libc_free(void* p);
void* __libc_calloc(size_t n, size_t size);
void* __libc_realloc(void* p, size_t n);
void* __libc_memalign(size_t alignment, size_t n);
}

namespace {
std::atomic<int64_t> g_live{0}, g_peak{0};

void added(void* p) {
  if (!p) return;
  const int64_t now = g_live += static_cast<int64_t>(malloc_usable_size(p));
  int64_t peak = g_peak.load();
  while (now > peak && !g_peak.compare_exchange_weak(peak, now)) {
  }
}
void removed(void* p) {
  if (p) g_live -= static_cast<int64_t>(malloc_usable_size(p));
}
}  // namespace

extern "C" {
void* malloc(size_t n) {
  void* p = __libc_malloc(n);
  added(p);
  return p;
}
void free(void* p) {
  removed(p);
  __libc_free(p);
}
void* calloc(size_t n, size_t size) {
  void* p = __libc_calloc(n, size);
  added(p);
  return p;
}
void* realloc(void* q, size_t n) {
  const int64_t old = q ? static_cast<int64_t>(malloc_usable_size(q)) : 0;
  void* p = __libc_realloc(q, n);
  if (p || n == 0) g_live -= old;  // moved or freed; on failure q stays
  added(p);
  return p;
}
void* memalign(size_t alignment, size_t n) {
  void* p = __libc_memalign(alignment, n);
  added(p);
  return p;
}
void* aligned_alloc(size_t alignment, size_t n) { return memalign(alignment, n); }
int posix_memalign(void** out, size_t alignment, size_t n) {
  void* p = __libc_memalign(alignment, n);
  if (!p) return ENOMEM;
  added(p);
  *out = p;
  return 0;
}
}

namespace {
using pgmorl_learner::MopgConfig;
using pgmorl_learner::MopgLearner;

// Peak heap above the starting level while an in-process learner of steps_per_env x 2 envs is
// built and runs two iterations (the second with the minibatch caches of the first in place).
// The evaluation, whose memory does not grow with the batch (a fresh env, ~13 MB here) and would
// hide the batch's peak at small sizes, is replaced by a constant answer.
int64_t learnerPeak(const pgmorl_sim::ProblemInfo& info, int steps_per_env) {
  MopgConfig cfg;
  cfg.total_iterations = 10;
  cfg.steps_per_env = steps_per_env;
  cfg.num_envs = 2;
  const pgmorl::NetShape shape{info.obs_dim, info.act_dim, info.obj_dim, 64};
  pgmorl::PolicyState state = pgmorl::PolicyState::fresh(shape, 1);
  const pgmorl_learner::EvalFn eval = [&info](const pgmorl::ActorPolicy&, int episodes, uint64_t) {
    pgmorl_sim::EvalResult r;
    r.mean_objectives.assign(info.obj_dim, 0.0);
    r.episode_objectives.assign(static_cast<size_t>(episodes) * info.obj_dim, 0.0);
    r.episode_lengths.assign(episodes, 1);
    return r;
  };
  const int64_t base = g_live.load();
  g_peak = base;
  {
    pgmorl_sim::InProcessSim sim = pgmorl_sim::inProcessSim(info.name, cfg.num_envs, 3);
    MopgLearner learner(cfg, std::move(state), std::vector<double>(info.obj_dim, 1.0 / info.obj_dim), 3, sim.rollout,
                        eval);
    learner.iterate(0);
    learner.iterate(1);
  }
  return g_peak.load() - base;
}
}  // namespace

TEST(MopgMemory, CountingAllocatorSeesVectors) {
  const int64_t before = g_live.load();
  std::vector<double>* v = new std::vector<double>(1 << 20);
  EXPECT_GE(g_live.load() - before, int64_t(8) << 20);
  delete v;
  EXPECT_LT(g_live.load() - before, 4096);
}

TEST(MopgMemory, BatchBytesPerStepBoundsThePeakOfAnIteration) {
  // the per-step growth of the peak must stay within the estimate and not be far below it
  for (const char* name : {"MO-Hopper-v2", "MO-Ant-v2"}) {
    const auto& info = pgmorl_sim::problemInfo(name);
    const int small_T = 512, large_T = 2560;
    const int64_t small = learnerPeak(info, small_T), large = learnerPeak(info, large_T);
    const double per_step = static_cast<double>(large - small) / ((large_T - small_T) * 2);
    const double estimate = static_cast<double>(
        pgmorl_learner::batchBytesPerStep(pgmorl::NetShape{info.obs_dim, info.act_dim, info.obj_dim, 64}, 32));
    std::printf("%s: measured peak %.1f bytes per step in process, estimate %.0f\n", name, per_step, estimate);
    EXPECT_LE(per_step, estimate) << name;
    EXPECT_GE(per_step, 0.7 * estimate) << name;
  }
}

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
