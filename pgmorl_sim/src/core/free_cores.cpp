#include "pgmorl_sim/free_cores.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace pgmorl_sim {

int parseRunning(const std::string& line) {
  std::istringstream in(line);
  std::string a, b, c, rt;
  if (!(in >> a >> b >> c >> rt)) throw std::invalid_argument("parseRunning: '" + line + "' has fewer than 4 fields");
  const std::size_t slash = rt.find('/');
  if (slash == std::string::npos || slash == 0)
    throw std::invalid_argument("parseRunning: field 4 of '" + line + "' is not running/total");
  try {
    std::size_t used = 0;
    const int r = std::stoi(rt.substr(0, slash), &used);
    if (used != slash || r < 0) throw std::invalid_argument("bad");
    return r;
  } catch (const std::exception&) {
    throw std::invalid_argument("parseRunning: field 4 of '" + line + "' is not running/total");
  }
}

CoreLoad readCoreLoad(int samples, int spacing_us) {
  CoreLoad l;
  const long n = sysconf(_SC_NPROCESSORS_ONLN);
  l.cores = n > 0 ? static_cast<int>(n) : 1;
  l.running = 0;
  for (int i = 0; i < std::max(1, samples); ++i) {
    if (i > 0) std::this_thread::sleep_for(std::chrono::microseconds(spacing_us));
    std::ifstream f("/proc/loadavg");
    std::string line;
    if (!f || !std::getline(f, line)) throw std::runtime_error("readCoreLoad: cannot read /proc/loadavg");
    const int r = parseRunning(line);
    l.running = i == 0 ? r : std::min(l.running, r);
  }
  l.running = std::max(1, l.running);
  return l;
}

int threadsForFreeCores(const CoreLoad& load, int max_threads, int envs) {
  const int free = std::max(0, load.cores - load.running);
  int t = 1 + free;
  if (max_threads > 0) t = std::min(t, max_threads);
  return std::max(1, std::min(t, envs));
}

}  // namespace pgmorl_sim
