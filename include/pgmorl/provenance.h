#pragma once
// What made a run folder: the code (commit, and whether tracked files differed from it), the build
// (type, compiler, flags), the machine (CPU model, host name) and the whole configuration as loaded.
// Written when a run starts, so that a result can be traced to the code and settings that made it
// and runs of different code are never averaged unknowingly (scripts/pgmorl_report.py reads it back).
//   <dir>/provenance.txt   "key: value" lines: code_version, commit, dirty, build_type, compiler,
//                          cxx_flags, cpu, host, and resumed_by lines for resumes by other code
//   <dir>/config.yaml      the configuration the run was started with (YAML text the caller makes)
// Every kind of run folder (evolution runs, META in the graph and in process) records it this way.
#include <map>
#include <string>

namespace pgmorl {

// Writes both files for a run that starts now (replacing those of an earlier run in the folder).
// Throws std::runtime_error naming the file on a write error.
void writeProvenance(const std::string& dir, const std::string& config_yaml);
// For a resumed run: adds "resumed_by: <version>" to provenance.txt when this code's version is
// not the one that started the run; writes both files when the folder has none (a run started
// before folders recorded provenance).
void noteResumeProvenance(const std::string& dir, const std::string& config_yaml);
// What a run records when it takes its folder: writeProvenance for a new run, noteResumeProvenance
// for a resumed one.
void recordProvenance(const std::string& dir, const std::string& config_yaml, bool resumed);
// The key/value lines of <dir>/provenance.txt (the last value of a repeated key wins, except
// resumed_by, whose values are joined with spaces); empty when the folder has none.
std::map<std::string, std::string> readProvenance(const std::string& dir);

}  // namespace pgmorl
