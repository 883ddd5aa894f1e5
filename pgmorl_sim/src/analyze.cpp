// pgmorl_analyze: Pareto analysis of a finished run's archive (policy families, continuous front,
// interpolation accuracy as in the paper's Table 4), ROS-free, in process.
//   pgmorl_analyze RUN_DIR [options]
// RUN_DIR is a run's output folder (with policies/manifest.csv and the .policy files).
// Writes <policies>/families.csv and, into --out (default RUN_DIR/analysis): front.csv (segments or
// triangles), table4.csv (one row per sampled target), summary.txt; study.csv and methods.csv on
// request; --plot draws the pictures with scripts/pgmorl_analysis_plot.py.
// Exit status: 0 done, 2 bad input (no manifest, missing policy files, bad options, too few
// policies for the perplexity, k larger than the archive), 1 an unexpected failure.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "pgmorl/atomic_file.h"
#include "pgmorl/analysis/continuous_front.h"
#include "pgmorl/analysis/families.h"
#include "pgmorl_sim/env.h"
#include "pgmorl_sim/rollout.h"

namespace fs = std::filesystem;
using namespace pgmorl::analysis;

namespace {

struct BadInput : std::runtime_error {
  using std::runtime_error::runtime_error;
};

const char* kUsage =
    "usage: pgmorl_analyze RUN_DIR [options]\n"
    "  --out DIR             outputs (default RUN_DIR/analysis); families.csv goes next to the manifest\n"
    "                        unless --families-out FILE is given\n"
    "  --method M            tsne (default), pca, isomap, lle\n"
    "  --perplexity P        t-SNE perplexity (50)      --learning-rate L   t-SNE step (50)\n"
    "  --iterations N        t-SNE iterations (2000)    --tsne-seed S       (0; with --random-init)\n"
    "  --random-init         t-SNE from N(0, 1e-4^2) instead of the PCA start\n"
    "  --neighbours K        isomap / lle neighbours (10)\n"
    "  --k K                 number of families (default: best silhouette over 2..--k-max 8)\n"
    "  --restarts R          k-means++ restarts (10)    --seed S   k-means and sampling seed (0)\n"
    "  --edge-factor F       3 objectives: drop triangles with an edge > F x median edge (3; 0 keeps all)\n"
    "  --intra N --inter N   Table 4 samples (default 1000/100 for 2 objectives, 20000/5000 for 3)\n"
    "  --no-accuracy         skip Table 4 (no simulation)\n"
    "  --problem NAME        problem (default: the 'problem' line of RUN_DIR/run_summary.txt)\n"
    "  --eval-episodes N     deterministic episodes per evaluation (1)   --eval-seed S (0)\n"
    "  --threads T           evaluation threads (1)\n"
    "  --blend fold|plain    fold (default): normalisers folded into the first layers before blending;\n"
    "                        plain: every stored number blended linearly (for comparison)\n"
    "  --study               t-SNE parameter study (perplexity 40-80, learning rate 10-200, iterations 500-5000)\n"
    "  --compare-methods     PCA, Isomap, LLE and t-SNE with the same k, ARI against t-SNE\n"
    "  --plot                pictures (PNG) via scripts/pgmorl_analysis_plot.py (/usr/bin/python3, matplotlib)\n";

// Paper's Table 4 (mean relative errors, intra / inter family) [%].
const std::map<std::string, std::pair<double, double>> kPaperTable4 = {
    {"MO-HalfCheetah-v2", {0.39, 6.71}}, {"MO-Hopper-v2", {0.85, 88.62}}, {"MO-Swimmer-v2", {0.47, 2.81}},
    {"MO-Ant-v2", {3.94, 67.84}},        {"MO-Walker2d-v2", {0.52, 7.95}}, {"MO-Hopper-v3", {0.87, 17.34}}};

double number(const std::string& opt, const std::string& s) {
  char* e = nullptr;
  const double x = std::strtod(s.c_str(), &e);
  if (s.empty() || *e || !std::isfinite(x)) throw BadInput(opt + ": '" + s + "' is not a finite number");
  return x;
}
int integer(const std::string& opt, const std::string& s) {
  const double x = number(opt, s);
  if (x != std::floor(x) || std::fabs(x) > 1e9) throw BadInput(opt + ": '" + s + "' is not an integer");
  return static_cast<int>(x);
}

std::string problemFromSummary(const fs::path& run) {
  for (const fs::path& p : {run / "run_summary.txt", run.parent_path() / "run_summary.txt"}) {
    std::ifstream f(p);
    std::string key, value;
    while (f >> key) {
      std::getline(f, value);
      if (key == "problem") return value.substr(value.find_first_not_of(' '));
    }
  }
  return "";
}

void writeFront(const std::string& path, const Archive& a, const ContinuousFront& front) {
  pgmorl::AtomicFile f(path);  // every report file is written whole: complete or absent
  f << "kind,family,measure,v0,v1,v2\n";
  f.precision(10);
  for (const auto* set : {&front.intraElements(), &front.interElements()})
    for (const FrontElement& e : *set) {
      f << (e.family < 0 ? "inter" : "intra") << ',' << e.family << ',' << e.measure;
      for (size_t k = 0; k < 3; ++k)
        f << ',' << (k < e.vertices.size() ? std::to_string(a.manifest.entries[e.vertices[k]].policy_id) : "");
      f << '\n';
    }
  f.commit();
}

}  // namespace

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // progress lines appear as they happen, also through pipes
  try {
    std::string run, out, families_out, problem;
    FamilyOptions fo;
    FrontOptions fro;
    int intra = -1, inter = -1, episodes = 1, threads = 1;
    uint64_t eval_seed = 0;
    bool accuracy = true, study = false, compare = false, plot = false;
    BlendMode blend = BlendMode::kFoldNormaliser;
    try {
      for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto val = [&]() -> std::string {
          if (i + 1 >= argc) throw BadInput(a + " needs a value");
          return argv[++i];
        };
        if (a == "-h" || a == "--help") {
          std::fputs(kUsage, stdout);
          return 0;
        } else if (a == "--out") out = val();
        else if (a == "--families-out") families_out = val();
        else if (a == "--method") fo.method = val();
        else if (a == "--perplexity") fo.tsne.perplexity = number(a, val());
        else if (a == "--learning-rate") fo.tsne.learning_rate = number(a, val());
        else if (a == "--iterations") fo.tsne.iterations = integer(a, val());
        else if (a == "--tsne-seed") fo.tsne.seed = static_cast<uint64_t>(integer(a, val()));
        else if (a == "--random-init") fo.tsne.pca_init = false;
        else if (a == "--neighbours") fo.neighbours = integer(a, val());
        else if (a == "--k") {
          fo.k = integer(a, val());
          if (fo.k < 1) throw BadInput("--k must be >= 1");
        } else if (a == "--k-max") fo.k_max = integer(a, val());
        else if (a == "--restarts") fo.restarts = integer(a, val());
        else if (a == "--seed") fo.seed = static_cast<uint64_t>(integer(a, val()));
        else if (a == "--edge-factor") fro.edge_factor = number(a, val());
        else if (a == "--intra") intra = integer(a, val());
        else if (a == "--inter") inter = integer(a, val());
        else if (a == "--no-accuracy") accuracy = false;
        else if (a == "--problem") problem = val();
        else if (a == "--eval-episodes") episodes = integer(a, val());
        else if (a == "--eval-seed") eval_seed = static_cast<uint64_t>(integer(a, val()));
        else if (a == "--threads") threads = integer(a, val());
        else if (a == "--blend") {
          const std::string b = val();
          if (b != "fold" && b != "plain") throw BadInput("--blend must be fold or plain, got '" + b + "'");
          blend = b == "fold" ? BlendMode::kFoldNormaliser : BlendMode::kPlain;
        } else if (a == "--study") study = true;
        else if (a == "--compare-methods") compare = true;
        else if (a == "--plot") plot = true;
        else if (!a.empty() && a[0] == '-') throw BadInput("unknown option " + a);
        else if (run.empty()) run = a;
        else throw BadInput("more than one run folder given: " + run + ", " + a);
      }
      if (run.empty()) throw BadInput("the output folder of a run is required");
      if (intra < -1 || inter < -1 || (intra == 0 && inter == 0 && accuracy))
        throw BadInput("--intra / --inter must be >= 0 and not both 0 (use --no-accuracy)");
      if (episodes < 1) throw BadInput("--eval-episodes must be >= 1");
      if (threads < 1) throw BadInput("--threads must be >= 1");
      if (fo.restarts < 1) throw BadInput("--restarts must be >= 1");
      if (fo.k_max < 2) throw BadInput("--k-max must be >= 2");
      fo.tsne.validate();
    } catch (const std::invalid_argument& e) {
      throw BadInput(e.what());
    }

    Archive archive;
    try {
      archive = loadArchive(run);
    } catch (const std::exception& e) {
      throw BadInput(e.what());
    }
    const size_t n = archive.policies.size();
    const int m = static_cast<int>(archive.manifest.objective_names.size());
    if (m != 2 && m != 3)
      throw BadInput(archive.manifest.path + " has " + std::to_string(m) +
                     " objectives; the continuous front is built for 2 or 3");
    const fs::path policies_dir = fs::path(archive.manifest.path).parent_path();
    const fs::path run_dir = policies_dir.filename() == "policies" ? policies_dir.parent_path() : policies_dir;
    if (out.empty()) out = (run_dir / "analysis").string();
    if (families_out.empty()) families_out = (policies_dir / "families.csv").string();
    if (problem.empty() && accuracy) {
      problem = problemFromSummary(run_dir);
      if (problem.empty())
        throw BadInput("no run_summary.txt with a problem line next to " + archive.manifest.path +
                       ": give --problem NAME (or --no-accuracy)");
    }
    std::shared_ptr<const mjModel> model;
    if (accuracy) {
      try {
        const auto& info = pgmorl_sim::problemInfo(problem);
        const auto& s = archive.policies[0].shape;
        if (info.obj_dim != m || s.obs_dim != info.obs_dim || s.act_dim != info.act_dim)
          throw BadInput("the archive's policies (obs " + std::to_string(s.obs_dim) + ", act " +
                         std::to_string(s.act_dim) + ", " + std::to_string(m) + " objectives) do not fit " + problem);
        model = pgmorl_sim::loadModel(info);
      } catch (const std::invalid_argument& e) {
        throw BadInput(e.what());
      }
    }
    fs::create_directories(out);
    std::printf("archive %s: %zu policies, %d objectives\n", archive.manifest.path.c_str(), n, m);

    const Matrix params = actorParameters(archive.policies);
    const auto objectives = archive.objectives();
    FamilyResult fam;
    try {
      fam = findFamilies(params, objectives, fo);
    } catch (const std::invalid_argument& e) {
      throw BadInput(e.what());
    }
    writeFamilies(families_out, archive.manifest, fam);
    std::printf("families: %s embedding (%.2f s), k-means k = %d%s -> %s\n", fo.method.c_str(), fam.embed_seconds, fam.k,
                fo.k ? " (given)" : " (best silhouette)", families_out.c_str());
    for (size_t i = 0; i < fam.silhouettes.size() && !fo.k; ++i)
      std::printf("  silhouette k=%zu %.4f\n", i + 2, fam.silhouettes[i]);
    std::vector<int> sizes(fam.k, 0);
    for (int f : fam.family) ++sizes[f];
    for (int f = 0; f < fam.k; ++f) std::printf("  family %d: %d policies\n", f, sizes[f]);

    const ContinuousFront front(objectives, fam.family, fro);
    writeFront((fs::path(out) / "front.csv").string(), archive, front);
    std::printf("continuous front: %zu intra-family and %zu inter-family %s -> %s/front.csv\n",
                front.intraElements().size(), front.interElements().size(), m == 2 ? "segments" : "triangles",
                out.c_str());

    pgmorl::AtomicFile summary((fs::path(out) / "summary.txt").string());
    summary.precision(10);
    summary << "manifest " << archive.manifest.path << "\npolicies " << n << "\nobjectives " << m << "\nmethod "
            << fo.method << "\nperplexity " << fo.tsne.perplexity << "\nlearning_rate " << fo.tsne.learning_rate
            << "\niterations " << fo.tsne.iterations << "\nk " << fam.k << "\nembed_seconds " << fam.embed_seconds
            << "\nintra_elements " << front.intraElements().size() << "\ninter_elements "
            << front.interElements().size() << "\n";

    if (compare) {
      pgmorl::AtomicFile mc((fs::path(out) / "methods.csv").string());
      mc << "method,policy_id,family,embed_x,embed_y,ari_vs_tsne\n";
      mc.precision(10);
      FamilyOptions t = fo;
      t.method = "tsne";
      t.k = fam.k;
      const FamilyResult ref = fo.method == "tsne" ? fam : findFamilies(params, objectives, t);
      std::printf("embedding methods (k = %d, ARI against t-SNE's families):\n", fam.k);
      for (const char* meth : {"tsne", "pca", "isomap", "lle"}) {
        FamilyOptions o = t;
        o.method = meth;
        try {
          const FamilyResult r = o.method == "tsne" ? ref : findFamilies(params, objectives, o);
          const double ari = adjustedRandIndex(ref.family, r.family);
          std::printf("  %-7s ARI %.4f (%.2f s)\n", meth, ari, r.embed_seconds);
          for (size_t i = 0; i < n; ++i)
            mc << meth << ',' << archive.manifest.entries[i].policy_id << ',' << r.family[i] << ','
               << r.embedding(i, 0) << ',' << r.embedding(i, 1) << ',' << ari << '\n';
        } catch (const std::invalid_argument& e) {
          std::printf("  %-7s skipped: %s\n", meth, e.what());
        }
      }
      mc.commit();
    }

    if (study) {
      pgmorl::AtomicFile sc((fs::path(out) / "study.csv").string());
      sc << "parameter,value,ari_vs_default,kl,seconds,note\n";
      std::printf("t-SNE parameter study (k = %d, ARI against the default families):\n", fam.k);
      for (const StudyRow& r : tsneParameterStudy(params, fo, fam.k)) {
        sc << r.parameter << ',' << r.value << ',' << r.ari << ',' << r.kl << ',' << r.seconds << ",\"" << r.note
           << "\"\n";
        if (r.note.empty())
          std::printf("  %-13s %6g ARI %.4f KL %.4f (%.2f s)\n", r.parameter.c_str(), r.value, r.ari, r.kl, r.seconds);
        else
          std::printf("  %-13s %6g skipped: %s\n", r.parameter.c_str(), r.value, r.note.c_str());
      }
      sc.commit();
    }

    if (accuracy) {
      if (intra < 0) intra = m == 2 ? 1000 : 20000;
      if (inter < 0) inter = m == 2 ? 100 : 5000;
      const auto eval = [&](const pgmorl::PolicyState& p) {
        return pgmorl_sim::evaluate(p, problem, episodes, eval_seed, model).mean_objectives;
      };
      // the noise floor: the archived policies themselves, re-evaluated with this seed
      double floor_sum = 0;
      for (size_t i = 0; i < n; ++i) floor_sum += relativeError(eval(archive.policies[i]), objectives[i]);
      const AccuracyReport rep =
          measureAccuracy(front, archive.policies, intra, inter, fo.seed, eval, threads, blend);
      pgmorl::AtomicFile tc((fs::path(out) / "table4.csv").string());
      tc.precision(10);
      tc << "kind,family,policy_ids,coefficients";
      for (int k = 0; k < m; ++k) tc << ",target_" << k;
      for (int k = 0; k < m; ++k) tc << ",evaluated_" << k;
      tc << ",relative_error\n";
      for (const AccuracySample& s : rep.samples) {
        tc << (s.inter ? "inter" : "intra") << ',' << s.family << ',';
        for (size_t k = 0; k < s.vertices.size(); ++k)
          tc << (k ? " " : "") << archive.manifest.entries[s.vertices[k]].policy_id;
        tc << ',';
        for (size_t k = 0; k < s.coefficients.size(); ++k) tc << (k ? " " : "") << s.coefficients[k];
        for (double v : s.target) tc << ',' << v;
        for (double v : s.evaluated) tc << ',' << v;
        tc << ',' << s.error << '\n';
      }
      tc.commit();
      const auto paper = kPaperTable4.find(problem);
      std::printf("Table 4 (%s, relative error ||F - T|| / ||T||, %s blend, %d episode(s), seed %llu, %.1f s):\n",
                  problem.c_str(), blend == BlendMode::kPlain ? "plain" : "folded-normaliser", episodes,
                  static_cast<unsigned long long>(eval_seed), rep.seconds);
      std::printf("  %-13s %8s %10s %10s\n", "", "samples", "ours", "paper");
      auto row = [&](const char* name, int count, double ours, double pap) {
        char paper_txt[32] = "-";
        if (!std::isnan(pap)) std::snprintf(paper_txt, sizeof paper_txt, "%.2f%%", pap);
        std::printf("  %-13s %8d %9.2f%% %10s\n", name, count, 100 * ours, paper_txt);
      };
      const double nan = std::nan("");
      row("intra-family", rep.count_intra, rep.mean_intra, paper == kPaperTable4.end() ? nan : paper->second.first);
      row("inter-family", rep.count_inter, rep.mean_inter, paper == kPaperTable4.end() ? nan : paper->second.second);
      std::printf("  archive re-evaluated: %.2f%% mean relative error against the manifest (noise floor)\n",
                  100 * floor_sum / n);
      summary << "problem " << problem << "\nblend " << (blend == BlendMode::kPlain ? "plain" : "fold") << "\neval_episodes " << episodes << "\neval_seed " << eval_seed
              << "\nintra_samples " << rep.count_intra << "\nintra_mean_relative_error " << rep.mean_intra
              << "\ninter_samples " << rep.count_inter << "\ninter_mean_relative_error " << rep.mean_inter
              << "\narchive_reevaluation_error " << floor_sum / n << "\naccuracy_seconds " << rep.seconds << "\n";
    }
    summary.commit();

    if (plot) {
      const std::string cmd = std::string("/usr/bin/python3 '") + PGMORL_ANALYSIS_PLOT + "' '" + out + "' '" +
                              families_out + "' '" + archive.manifest.path + "'";
      std::fflush(stdout);
      const int rc = std::system(cmd.c_str());
      if (rc != 0) {
        std::fprintf(stderr, "pgmorl_analyze: the plot script failed (%s)\n", cmd.c_str());
        return 1;
      }
    }
    return 0;
  } catch (const BadInput& e) {
    std::fprintf(stderr, "pgmorl_analyze: %s\n%s", e.what(), kUsage);
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "pgmorl_analyze: %s\n", e.what());
    return 1;
  }
}
