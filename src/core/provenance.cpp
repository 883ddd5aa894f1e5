// Provenance files of a run folder (provenance.h).
#include "pgmorl/provenance.h"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "pgmorl/build_info.h"

namespace pgmorl {

namespace {

std::string provenancePath(const std::string& dir) { return dir + "/provenance.txt"; }

// Temporary name, checked writes and close, then rename: never a half-written file under its name.
void writeWhole(const std::string& path, const std::string& text) {
  const std::string tmp = path + ".tmp";
  FILE* f = std::fopen(tmp.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path);
  const bool ok = std::fwrite(text.data(), 1, text.size(), f) == text.size() && std::fflush(f) == 0 &&
                  fsync(fileno(f)) == 0;
  const bool closed = std::fclose(f) == 0;
  if (!ok || !closed || std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error("write error on " + path);
  }
}

std::string hostName() {
  char buf[256] = {};
  if (gethostname(buf, sizeof buf - 1) != 0) return "unknown";
  return buf;
}

std::string provenanceText() {
  const pgmorl::BuildInfo& b = pgmorl::buildInfo();
  std::ostringstream os;
  os << "code_version: " << b.codeVersion() << "\n"
     << "commit: " << b.commit << "\n"
     << "dirty: " << b.dirty << "\n"
     << "build_type: " << b.build_type << "\n"
     << "compiler: " << b.compiler << "\n"
     << "cxx_flags: " << b.cxx_flags << "\n"
     << "cpu: " << pgmorl::cpuModel() << "\n"
     << "host: " << hostName() << "\n";
  if (b.commit == "unknown") os << "build_record: " << b.source << "\n";
  return os.str();
}

}  // namespace

void writeProvenance(const std::string& dir, const std::string& config_yaml) {
  writeWhole(dir + "/config.yaml", config_yaml);
  writeWhole(provenancePath(dir), provenanceText());
}

void recordProvenance(const std::string& dir, const std::string& config_yaml, bool resumed) {
  if (resumed)
    noteResumeProvenance(dir, config_yaml);
  else
    writeProvenance(dir, config_yaml);
}

void noteResumeProvenance(const std::string& dir, const std::string& config_yaml) {
  const auto kv = readProvenance(dir);
  if (kv.empty()) {
    writeProvenance(dir, config_yaml);
    return;
  }
  const std::string mine = pgmorl::buildInfo().codeVersion();
  if (kv.count("code_version") && kv.at("code_version") == mine) return;
  std::ifstream in(provenancePath(dir));
  std::ostringstream os;
  os << in.rdbuf() << "resumed_by: " << mine << "\n";
  writeWhole(provenancePath(dir), os.str());
}

std::map<std::string, std::string> readProvenance(const std::string& dir) {
  std::map<std::string, std::string> kv;
  std::ifstream in(provenancePath(dir));
  std::ostringstream text;
  text << in.rdbuf();
  for (const auto& [key, value] : keyValueLines(text.str())) {
    if (key == "resumed_by" && kv.count(key)) kv[key] += " " + value;
    else kv[key] = value;
  }
  return kv;
}

}  // namespace pgmorl
