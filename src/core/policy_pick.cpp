#include "pgmorl/policy_pick.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace pgmorl {

namespace {

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::stringstream ss(line);
  while (std::getline(ss, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.push_back("");
  return out;
}

double toNumber(const std::string& s, const std::string& where) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (s.empty() || *end != '\0' || !std::isfinite(x))
    throw std::invalid_argument("readManifest: " + where + ": '" + s + "' is not a finite number");
  return x;
}

void ranges(const Manifest& m, std::vector<double>& lo, std::vector<double>& span) {
  const size_t d = m.objective_names.size();
  lo.assign(d, std::numeric_limits<double>::infinity());
  std::vector<double> hi(d, -std::numeric_limits<double>::infinity());
  for (const auto& e : m.entries)
    for (size_t i = 0; i < d; ++i) {
      lo[i] = std::min(lo[i], e.objectives[i]);
      hi[i] = std::max(hi[i], e.objectives[i]);
    }
  span.resize(d);
  for (size_t i = 0; i < d; ++i) span[i] = hi[i] > lo[i] ? hi[i] - lo[i] : 1.0;
}

}  // namespace

std::string manifestLeadingColumns(const std::vector<std::string>& objective_names) {
  std::string h = "policy_id";
  for (std::string n : objective_names) {
    for (char& c : n)
      if (c == ' ' || c == ',') c = '_';
    h += ",obj_" + n;
  }
  for (size_t k = 0; k < objective_names.size(); ++k) h += ",w" + std::to_string(k + 1);
  return h;
}

std::string formatManifest(const std::vector<std::string>& objective_names, const std::vector<ManifestEntry>& entries) {
  const size_t m = objective_names.size();
  std::ostringstream o;
  o.precision(17);
  o << manifestLeadingColumns(objective_names) << ",generation,file\n";
  for (const ManifestEntry& e : entries) {
    if (e.objectives.size() != m || e.weight.size() != m)
      throw std::invalid_argument("formatManifest: policy " + std::to_string(e.policy_id) + " has " +
                                  std::to_string(e.objectives.size()) + " objectives and " +
                                  std::to_string(e.weight.size()) + " weight entries, expected " + std::to_string(m));
    o << e.policy_id;
    for (double f : e.objectives) o << ',' << f;
    for (double w : e.weight) o << ',' << w;
    o << ',' << e.generation << ',' << e.file << '\n';
  }
  return o.str();
}

Manifest readManifest(const std::string& location) {
  namespace fs = std::filesystem;
  const std::vector<fs::path> tries = {fs::path(location) / "policies" / "manifest.csv",
                                       fs::path(location) / "manifest.csv", fs::path(location)};
  Manifest m;
  for (const auto& p : tries)
    if (fs::is_regular_file(p)) {
      m.path = fs::absolute(p).lexically_normal().string();
      break;
    }
  if (m.path.empty())
    throw std::runtime_error("readManifest: no manifest at " + tries[0].string() + " or " + tries[1].string() +
                             " (is '" + location + "' the output folder of a run?)");
  std::ifstream in(m.path);
  std::string line;
  if (!std::getline(in, line)) throw std::invalid_argument("readManifest: " + m.path + " is empty");
  const auto head = splitCsv(line);
  int id_col = -1, gen_col = -1, file_col = -1;
  std::vector<int> obj_cols, w_cols;
  for (size_t c = 0; c < head.size(); ++c) {
    const std::string& h = head[c];
    if (h == "policy_id") id_col = static_cast<int>(c);
    else if (h == "generation") gen_col = static_cast<int>(c);
    else if (h == "file") file_col = static_cast<int>(c);
    else if (h.rfind("obj_", 0) == 0) { obj_cols.push_back(static_cast<int>(c)); m.objective_names.push_back(h.substr(4)); }
    else if (h.size() > 1 && h[0] == 'w' && h.find_first_not_of("0123456789", 1) == std::string::npos) w_cols.push_back(static_cast<int>(c));
  }
  if (id_col < 0 || gen_col < 0 || file_col < 0)
    throw std::invalid_argument("readManifest: " + m.path + " header lacks policy_id, generation or file: " + line);
  if (obj_cols.empty()) throw std::invalid_argument("readManifest: " + m.path + " has no obj_<name> columns");
  if (w_cols.size() != obj_cols.size())
    throw std::invalid_argument("readManifest: " + m.path + " has " + std::to_string(obj_cols.size()) +
                                " objective columns but " + std::to_string(w_cols.size()) + " weight columns");
  const fs::path dir = fs::path(m.path).parent_path();
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const auto cells = splitCsv(line);
    const std::string where = m.path + " line " + std::to_string(lineno);
    if (cells.size() != head.size())
      throw std::invalid_argument("readManifest: " + where + " has " + std::to_string(cells.size()) +
                                  " columns, the header " + std::to_string(head.size()));
    ManifestEntry e;
    e.policy_id = static_cast<int64_t>(toNumber(cells[id_col], where + " policy_id"));
    e.generation = static_cast<int64_t>(toNumber(cells[gen_col], where + " generation"));
    for (size_t i = 0; i < obj_cols.size(); ++i) {
      e.objectives.push_back(toNumber(cells[obj_cols[i]], where + " " + head[obj_cols[i]]));
      e.weight.push_back(toNumber(cells[w_cols[i]], where + " " + head[w_cols[i]]));
    }
    if (cells[file_col].empty()) throw std::invalid_argument("readManifest: " + where + " has an empty file");
    const fs::path f(cells[file_col]);
    e.file = (f.is_absolute() ? f : dir / f).lexically_normal().string();
    m.entries.push_back(e);
  }
  if (m.entries.empty()) throw std::invalid_argument("readManifest: " + m.path + " lists no policies");
  return m;
}

size_t pickNearestObjectives(const Manifest& m, const std::vector<double>& target, bool normalized, double* distance) {
  const size_t d = m.objective_names.size();
  if (target.size() != d)
    throw std::invalid_argument("pickNearestObjectives: target has " + std::to_string(target.size()) +
                                " values but the run has " + std::to_string(d) + " objectives");
  for (double x : target)
    if (!std::isfinite(x)) throw std::invalid_argument("pickNearestObjectives: target values must be finite");
  if (m.entries.empty()) throw std::invalid_argument("pickNearestObjectives: empty manifest");
  std::vector<double> lo, span;
  ranges(m, lo, span);
  size_t best = 0;
  double best_d2 = std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < m.entries.size(); ++k) {
    double d2 = 0.0;
    for (size_t i = 0; i < d; ++i) {
      const double diff = (m.entries[k].objectives[i] - target[i]) / (normalized ? span[i] : 1.0);
      d2 += diff * diff;
    }
    if (d2 < best_d2) { best_d2 = d2; best = k; }
  }
  if (distance) *distance = std::sqrt(best_d2);
  return best;
}

size_t pickForPreference(const Manifest& m, const std::vector<double>& weight, double* utility) {
  const size_t d = m.objective_names.size();
  if (weight.size() != d)
    throw std::invalid_argument("pickForPreference: weight has " + std::to_string(weight.size()) +
                                " entries but the run has " + std::to_string(d) + " objectives");
  double sum = 0.0;
  for (double w : weight) {
    if (!std::isfinite(w) || w < 0.0) throw std::invalid_argument("pickForPreference: weight entries must be finite and >= 0");
    sum += w;
  }
  if (!(sum > 0.0)) throw std::invalid_argument("pickForPreference: weight must have a positive entry");
  if (m.entries.empty()) throw std::invalid_argument("pickForPreference: empty manifest");
  std::vector<double> lo, span;
  ranges(m, lo, span);
  size_t best = 0;
  double best_u = -std::numeric_limits<double>::infinity();
  for (size_t k = 0; k < m.entries.size(); ++k) {
    double u = 0.0;
    for (size_t i = 0; i < d; ++i) u += weight[i] / sum * (m.entries[k].objectives[i] - lo[i]) / span[i];
    if (u > best_u) { best_u = u; best = k; }
  }
  if (utility) *utility = best_u;
  return best;
}

}  // namespace pgmorl
