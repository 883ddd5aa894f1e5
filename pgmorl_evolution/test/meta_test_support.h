#pragma once
// The small META run the meta tests compare against: an in-process pgmorl_learner::runMeta with the
// settings of meta_node.test and meta_hang.test (MO-Swimmer-v2, seed 3, eval_episodes 1 as in
// config/swimmer_v2.yaml), so that the same run through the graph, through the learner pool or
// in-process must write the same result files.
#include <string>

#include <gtest/gtest.h>

#include <pgmorl_learner/meta.h>

#include "pgmorl/test_support/brute_force.h"

namespace pgmorl
{
namespace test_support
{
inline pgmorl_learner::MetaConfig tinyMetaConfig()
{
  pgmorl_learner::MetaConfig cfg;
  cfg.problem = "MO-Swimmer-v2";
  cfg.seed = 3;
  cfg.env_steps = 1600;
  cfg.meta_batch = 3;
  cfg.fast_batch = 2;
  cfg.rollout_steps = 50;
  cfg.adapt_weights = 4;
  cfg.adapt_steps = 1;
  cfg.eval_episodes = 1;
  return cfg;
}

// Each result file of a META run (meta_log.csv is left out: it holds wall times) is present in
// `expected` and byte-identical in `actual`.
inline void expectSameMetaResults(const std::string& actual, const std::string& expected)
{
  for (const char* f : { "policies/manifest.csv", "adapted.csv", "front.txt", "meta.policy" })
  {
    EXPECT_FALSE(readFile(expected + "/" + f).empty()) << expected << "/" << f;
    EXPECT_EQ(readFile(actual + "/" + f), readFile(expected + "/" + f)) << f;
  }
}
}  // namespace test_support
}  // namespace pgmorl
