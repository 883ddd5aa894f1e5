// Free cores from /proc/loadavg: the parser on hand-written lines, the thread rule on hand cases,
// and a busy thread of this test seen by a real read of this machine.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "pgmorl_sim/free_cores.h"

using pgmorl_sim::CoreLoad;

TEST(FreeCores, ParsesTheRunnableCount) {
  EXPECT_EQ(pgmorl_sim::parseRunning("0.52 0.58 0.59 2/412 12345"), 2);
  EXPECT_EQ(pgmorl_sim::parseRunning("3.00 2.10 1.00 17/1024 99\n"), 17);
  for (const char* bad : {"", "0.5 0.5 0.5", "0.5 0.5 0.5 x/3 1", "0.5 0.5 0.5 /3 1", "0.5 0.5 0.5 4 1",
                          "0.5 0.5 0.5 -1/3 1", "0.5 0.5 0.5 2x/3 1"})
    EXPECT_THROW(pgmorl_sim::parseRunning(bad), std::invalid_argument) << "'" << bad << "'";
}

TEST(FreeCores, ThreadRuleByHand) {
  // 2 cores, only the caller running: one core free -> 2 threads
  EXPECT_EQ(pgmorl_sim::threadsForFreeCores(CoreLoad{2, 1}, 0, 4), 2);
  // 2 cores, another learner's thread running too: none free -> 1
  EXPECT_EQ(pgmorl_sim::threadsForFreeCores(CoreLoad{2, 2}, 0, 4), 1);
  // oversubscribed: still 1
  EXPECT_EQ(pgmorl_sim::threadsForFreeCores(CoreLoad{2, 5}, 0, 4), 1);
  // 16 cores, 3 running (the caller and 2 others): 13 free -> 14, capped by the envs, then by max_threads
  EXPECT_EQ(pgmorl_sim::threadsForFreeCores(CoreLoad{16, 3}, 0, 8), 8);
  EXPECT_EQ(pgmorl_sim::threadsForFreeCores(CoreLoad{16, 3}, 0, 64), 14);
  EXPECT_EQ(pgmorl_sim::threadsForFreeCores(CoreLoad{16, 3}, 4, 64), 4);
  // one env: one thread whatever is free
  EXPECT_EQ(pgmorl_sim::threadsForFreeCores(CoreLoad{16, 1}, 0, 1), 1);
}

TEST(FreeCores, ReadsThisMachine) {
  const CoreLoad idle = pgmorl_sim::readCoreLoad();
  EXPECT_GE(idle.cores, 1);
  EXPECT_GE(idle.running, 1);  // the reader itself
  // a spinning thread is runnable at every read: running counts it and the reader
  std::atomic<bool> stop{false};
  std::thread spin([&] {
    while (!stop.load(std::memory_order_relaxed)) {
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  const CoreLoad busy = pgmorl_sim::readCoreLoad(5, 500);
  stop = true;
  spin.join();
  EXPECT_GE(busy.running, 2);
}

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
