#pragma once
// Test support only (ROS tests): polls cond() until it holds, `seconds` pass or ROS shuts down.
// spin = true also processes this node's callbacks between polls (tests without an AsyncSpinner).
#include <ros/ros.h>

#include <chrono>
#include <thread>

namespace pgmorl {
namespace test_support {

template <typename F>
bool waitFor(F cond, double seconds, bool spin = false, int poll_ms = 10) {
  const auto t0 = std::chrono::steady_clock::now();
  while (ros::ok() && !cond()) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > seconds) return false;
    if (spin) ros::spinOnce();
    std::this_thread::sleep_for(std::chrono::milliseconds(poll_ms));
  }
  return cond();
}

}  // namespace test_support
}  // namespace pgmorl
