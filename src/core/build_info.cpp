// Provenance of the running binaries; the build writes the record (cmake/build_info.cmake).
#include "pgmorl/build_info.h"

#include <fstream>
#include <sstream>

#ifndef PGMORL_BUILD_INFO_PATH
#define PGMORL_BUILD_INFO_PATH ""
#endif

namespace pgmorl {

std::string BuildInfo::codeVersion() const {
  if (commit == "unknown" || commit.empty()) return "unknown";
  return dirty == "true" ? commit + "-dirty" : commit;
}

std::vector<std::pair<std::string, std::string>> keyValueLines(const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string value = line.substr(colon + 1);
    value.erase(0, value.find_first_not_of(' '));
    out.emplace_back(line.substr(0, colon), value);
  }
  return out;
}

BuildInfo parseBuildInfo(const std::string& text, const std::string& source) {
  BuildInfo b;
  b.source = source;
  for (const auto& [key, value] : keyValueLines(text)) {
    if (key == "commit") b.commit = value;
    else if (key == "dirty") b.dirty = value;
    else if (key == "build_type") b.build_type = value;
    else if (key == "compiler") b.compiler = value;
    else if (key == "cxx_flags") b.cxx_flags = value;
  }
  return b;
}

const BuildInfo& buildInfo() {
  static const BuildInfo info = [] {
    const std::string path = PGMORL_BUILD_INFO_PATH;
    std::ifstream f(path);
    if (path.empty() || !f) {
      BuildInfo b;
      b.source = "no build record at '" + path + "'";
      return b;
    }
    std::ostringstream s;
    s << f.rdbuf();
    return parseBuildInfo(s.str(), path);
  }();
  return info;
}

std::string cpuModel() {
  std::ifstream f("/proc/cpuinfo");
  for (std::string line; std::getline(f, line);) {
    if (line.rfind("model name", 0) != 0) continue;
    const auto colon = line.find(':');
    if (colon == std::string::npos) continue;
    std::string v = line.substr(colon + 1);
    v.erase(0, v.find_first_not_of(" \t"));
    return v;
  }
  return "unknown";
}

}  // namespace pgmorl
