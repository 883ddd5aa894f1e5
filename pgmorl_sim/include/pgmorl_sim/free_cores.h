#pragma once
// How many of this machine's cores nobody else is using right now, so that a rollout may step its
// envs on more threads when a core would otherwise idle (the last task of a stage, running alone).
// Read from /proc/loadavg's count of runnable threads, which includes the reading thread itself.
#include <string>

namespace pgmorl_sim {

struct CoreLoad {
  int cores = 1;    // online cores [-]
  int running = 1;  // runnable threads at the moment of reading, the reader included [-]
};

// Parses the fourth field of a /proc/loadavg line ("0.52 0.58 0.59 2/412 12345" -> running 2).
// Throws std::invalid_argument naming the line when it does not have that form.
int parseRunning(const std::string& loadavg_line);

// This machine now: the cores online and the smallest running count of `samples` reads spaced
// `spacing_us` apart. The smallest, because the read right after a request arrives still sees the
// client's thread on its way to sleep, while a thread that keeps a core busy is seen by every read.
// Throws std::runtime_error when /proc/loadavg cannot be read.
CoreLoad readCoreLoad(int samples = 3, int spacing_us = 300);

// Threads for a rollout: 1 plus the cores left free by the other running threads (running counts the
// caller), at most max_threads (0: no limit but the cores) and at most envs (a thread steps whole envs).
int threadsForFreeCores(const CoreLoad& load, int max_threads, int envs);

}  // namespace pgmorl_sim
