#pragma once
// Provenance of the running binaries: what the build recorded (commit, whether tracked files
// differed from it, build type, compiler, C++ flags) and the CPU the process runs on. Runs write
// it into their folders, so a result can always be traced to the code and machine that made it.
#include <string>
#include <utility>
#include <vector>

namespace pgmorl {

struct BuildInfo {
  std::string commit = "unknown";  // 40 hex digits, or "unknown" (no git, or not a clone)
  std::string dirty = "unknown";   // "true" when tracked files differed from the commit, "false", "unknown"
  std::string build_type, compiler, cxx_flags;
  std::string source;              // the file it was read from, or why nothing was read
  // "<commit>" or "<commit>-dirty"; "unknown" when the commit is not known
  std::string codeVersion() const;
};

// The build's record (read once from the file the build wrote; fields stay "unknown"/empty and
// `source` says why when it is missing).
const BuildInfo& buildInfo();
// The "key: value" lines of a record (build record, provenance.txt), in order: the value without the
// spaces after the colon; lines without a colon are skipped.
std::vector<std::pair<std::string, std::string>> keyValueLines(const std::string& text);
// Parses "key: value" lines of a build record (unknown keys ignored).
BuildInfo parseBuildInfo(const std::string& text, const std::string& source);

// The CPU's model name (/proc/cpuinfo), "unknown" when not found.
std::string cpuModel();

}  // namespace pgmorl
