#include "pgmorl/analysis/families.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <stdexcept>

#include "pgmorl/atomic_file.h"
#include "pgmorl/network.h"

namespace pgmorl::analysis {

std::vector<std::vector<double>> Archive::objectives() const {
  std::vector<std::vector<double>> f;
  for (const auto& e : manifest.entries) f.push_back(e.objectives);
  return f;
}

Archive loadArchive(const std::string& location) {
  Archive a;
  a.manifest = pgmorl::readManifest(location);
  for (const auto& e : a.manifest.entries) {
    if (!std::filesystem::is_regular_file(e.file))
      throw std::runtime_error("policy file " + e.file + " (policy " + std::to_string(e.policy_id) + " of " +
                               a.manifest.path + ") does not exist: the analysis needs the policies' parameters");
    a.policies.push_back(pgmorl::PolicyState::load(e.file));
    if (!(a.policies.back().shape == a.policies.front().shape))
      throw std::invalid_argument("policy file " + e.file + " has another network shape than " +
                                  a.manifest.entries.front().file);
  }
  return a;
}

Matrix actorParameters(const std::vector<pgmorl::PolicyState>& policies) {
  if (policies.empty()) throw std::invalid_argument("actorParameters: no policies");
  Matrix x(static_cast<Eigen::Index>(policies.size()), static_cast<Eigen::Index>(policies[0].actor.size()));
  for (size_t i = 0; i < policies.size(); ++i) {
    if (policies[i].actor.size() != policies[0].actor.size())
      throw std::invalid_argument("actorParameters: actors of different sizes");
    for (size_t j = 0; j < policies[i].actor.size(); ++j)
      x(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)) = policies[i].actor[j];
  }
  return x;
}

FamilyResult findFamilies(const Matrix& params, const std::vector<std::vector<double>>& objectives,
                          const FamilyOptions& opt) {
  const int n = static_cast<int>(params.rows());
  if (static_cast<int>(objectives.size()) != n)
    throw std::invalid_argument("findFamilies: " + std::to_string(objectives.size()) + " objective vectors for " +
                                std::to_string(n) + " policies");
  if (opt.k < 0) throw std::invalid_argument("findFamilies: k must be >= 1 (or 0 to choose it), got " + std::to_string(opt.k));
  if (opt.k > n)
    throw std::invalid_argument("k = " + std::to_string(opt.k) + " is larger than the archive of " +
                                std::to_string(n) + " policies");
  if (n < 3) throw std::invalid_argument("the archive has " + std::to_string(n) + " policies; families need at least 3");
  FamilyResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.embedding = embed2(opt.method, params, opt.tsne, opt.neighbours);
  r.embed_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  KMeansResult km;
  if (opt.k == 0) {
    ChooseKResult ck = chooseK(r.embedding, opt.k_max, opt.restarts, opt.seed);
    km = std::move(ck.best);
    r.k = ck.k;
    r.silhouettes = ck.silhouettes;
  } else {
    km = kmeans(r.embedding, opt.k, opt.restarts, opt.seed);
    r.k = opt.k;
    if (opt.k >= 2 && opt.k <= n - 1) r.silhouettes = {silhouette(r.embedding, km.labels)};
  }
  // number families by ascending mean first objective
  std::vector<double> mean(r.k, 0.0);
  std::vector<int> count(r.k, 0);
  for (int i = 0; i < n; ++i) {
    mean[km.labels[i]] += objectives[i][0];
    ++count[km.labels[i]];
  }
  std::vector<int> order(r.k);
  std::iota(order.begin(), order.end(), 0);
  for (int c = 0; c < r.k; ++c) mean[c] = count[c] ? mean[c] / count[c] : 0.0;
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return mean[a] < mean[b]; });
  std::vector<int> rank(r.k);
  for (int c = 0; c < r.k; ++c) rank[order[c]] = c;
  r.family.resize(n);
  for (int i = 0; i < n; ++i) r.family[i] = rank[km.labels[i]];
  return r;
}

void writeFamilies(const std::string& path, const pgmorl::Manifest& m, const FamilyResult& r) {
  if (r.family.size() != m.entries.size())
    throw std::invalid_argument("writeFamilies: " + std::to_string(r.family.size()) + " labels for " +
                                std::to_string(m.entries.size()) + " policies");
  pgmorl::AtomicFile f(path);  // written whole: complete or absent
  f << "policy_id,family,embed_x,embed_y\n";
  f.precision(10);
  for (size_t i = 0; i < m.entries.size(); ++i)
    f << m.entries[i].policy_id << ',' << r.family[i] << ',' << r.embedding(i, 0) << ',' << r.embedding(i, 1) << '\n';
  f.commit();
}

std::vector<int> readFamilies(const std::string& path, const pgmorl::Manifest& m) {
  std::ifstream f(path);
  if (!f) throw std::runtime_error("no families file " + path + " (run pgmorl_analyze on the run first)");
  std::string line;
  std::getline(f, line);
  if (line.rfind("policy_id,family", 0) != 0)
    throw std::invalid_argument(path + ": header must start with policy_id,family");
  std::vector<int> fam;
  int row = 1;
  while (std::getline(f, line)) {
    ++row;
    if (line.empty()) continue;
    std::stringstream ss(line);
    std::string id, fa;
    std::getline(ss, id, ',');
    std::getline(ss, fa, ',');
    char* e1 = nullptr;
    char* e2 = nullptr;
    const long long pid = std::strtoll(id.c_str(), &e1, 10);
    const long fv = std::strtol(fa.c_str(), &e2, 10);
    // a label is at most the archive size: families are numbered 0..k-1 with k <= n
    if (id.empty() || fa.empty() || *e1 || *e2 || fv < 0 || static_cast<size_t>(fv) >= m.entries.size())
      throw std::invalid_argument(path + ": line " + std::to_string(row) + ": malformed row '" + line + "'");
    const size_t i = fam.size();
    if (i >= m.entries.size() || m.entries[i].policy_id != pid)
      throw std::invalid_argument(path + ": line " + std::to_string(row) + ": policy " + id +
                                  " does not match the manifest " + m.path + " (stale file: rerun pgmorl_analyze)");
    fam.push_back(static_cast<int>(fv));
  }
  if (fam.size() != m.entries.size())
    throw std::invalid_argument(path + ": " + std::to_string(fam.size()) + " rows for the manifest's " +
                                std::to_string(m.entries.size()) + " policies (stale file: rerun pgmorl_analyze)");
  return fam;
}

std::vector<StudyRow> tsneParameterStudy(const Matrix& params, const FamilyOptions& defaults, int k) {
  std::vector<StudyRow> rows;
  auto runOne = [&](const std::string& name, double value, const TsneOptions& t, const std::vector<int>* ref,
                    std::vector<int>* labels_out) {
    StudyRow r;
    r.parameter = name;
    r.value = value;
    try {
      const TsneResult tr = tsne(params, t);
      const KMeansResult km = kmeans(tr.embedding, k, defaults.restarts, defaults.seed);
      r.kl = tr.kl;
      r.seconds = tr.seconds;
      r.ari = ref ? adjustedRandIndex(*ref, km.labels) : 1.0;
      if (labels_out) *labels_out = km.labels;
    } catch (const std::invalid_argument& e) {
      r.note = e.what();
      r.ari = std::nan("");
    }
    rows.push_back(r);
  };
  std::vector<int> ref;
  runOne("default", 0.0, defaults.tsne, nullptr, &ref);
  if (!rows.back().note.empty()) throw std::invalid_argument(rows.back().note);
  for (double p : {40.0, 50.0, 60.0, 70.0, 80.0}) {
    TsneOptions t = defaults.tsne;
    t.perplexity = p;
    runOne("perplexity", p, t, &ref, nullptr);
  }
  for (double lr : {10.0, 50.0, 100.0, 200.0}) {
    TsneOptions t = defaults.tsne;
    t.learning_rate = lr;
    runOne("learning_rate", lr, t, &ref, nullptr);
  }
  for (int it : {500, 1000, 2000, 5000}) {
    TsneOptions t = defaults.tsne;
    t.iterations = it;
    runOne("iterations", it, t, &ref, nullptr);
  }
  return rows;
}

}  // namespace pgmorl::analysis
