// pgmorl_history CHECKPOINT OUT_DIR: rebuilds a run stage by stage from its checkpoint (which holds
// the complete input history of the evolution) and writes, for every stage, the state that the
// selection of the next tasks saw and what it chose:
//   OUT_DIR/<stage>/graph.csv       node,parent,w_1..w_m,f_1..f_m  (optimisation graph, L2-normalised weights)
//   OUT_DIR/<stage>/population.csv  policy_id,node,f_1..f_m
//   OUT_DIR/<stage>/archive.csv     policy_id,f_1..f_m            (external Pareto archive)
//   OUT_DIR/<stage>/tasks.csv       index,parent_policy,parent_node,iterations,w_1..w_m,p_1..p_m
//   OUT_DIR/<stage>/candidates.csv  member,node,status,w_1..w_m,p_1..p_m  (PGMORL: every candidate
//                                   task with its prediction, in population and weight order, as
//                                   the selection made them)
// plus OUT_DIR/run.txt with the run's identity and OUT_DIR/stages.csv, one row per stage:
//   stage,archive,population,candidates,raising_predictions,tasks
// where raising_predictions counts the candidates whose prediction would raise the archive's
// hypervolume (PGMORL; empty for the other algorithms). A run of PGMORL whose rows show 0 there has
// stalled: every prediction lies inside the archive, so the greedy step picks by sparsity or by
// candidate order alone; the tool names those stages. Used to inspect a run after the fact and to
// drive a second implementation of the selection with exactly our inputs (docs/RESULTS.md, density).
// Exit status 0 on success, 2 on bad input (unreadable or corrupt checkpoint, unwritable folder).
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "pgmorl/atomic_file.h"
#include "pgmorl_evolution/checkpoint.h"
#include "pgmorl_evolution/evolution.h"
#include "pgmorl_evolution/prediction.h"
#include "pgmorl_evolution/schedule.h"
#include "pgmorl_evolution/selection.h"
#include "pgmorl_evolution/selector.h"

namespace {

using pgmorl_evolution::Checkpoint;
using pgmorl_evolution::Evolution;
using pgmorl_evolution::EvolutionConfig;
using pgmorl_evolution::Task;

void makeDir(const std::string& dir) {
  if (::mkdir(dir.c_str(), 0755) != 0 && errno != EEXIST)
    throw std::runtime_error("cannot create folder " + dir + ": " + std::strerror(errno));
}

// A report file: formatted in memory and written whole by commit() (pgmorl::writeFileAtomic), so a
// full disk leaves no truncated report under its name.
struct OutFile : pgmorl::AtomicFile {
  explicit OutFile(const std::string& path) : pgmorl::AtomicFile(path) { *this << std::setprecision(17); }
};

void row(std::ostream& o, const std::vector<double>& v) {
  for (double x : v) o << ',' << x;
}

std::string header(const char* prefix, int m) {
  std::string s;
  for (int j = 1; j <= m; ++j) s += std::string(",") + prefix + std::to_string(j);
  return s;
}

// The run's configuration from the identity stored in its checkpoint: every selection setting the
// identity records (obj_dim, sizes, alpha, the schedule) put back over the defaults; the
// prediction fit is not recorded and comes from the command line. The warm-up's starts per weight
// are the roots per grid weight (pgmorl_plus/warmup_starts).
EvolutionConfig configOf(const pgmorl_evolution::RunIdentity& id, std::size_t num_roots) {
  EvolutionConfig c;
  c.algorithm = pgmorl_evolution::parseAlgorithm(id.algorithm);
  c.seed = id.seed;
  c.obj_dim = id.obj_dim;
  c.num_tasks = id.num_tasks;
  c.delta_weight = id.delta_weight;
  c.min_weight = id.min_weight;
  c.max_weight = id.max_weight;
  c.sparsity_alpha = id.sparsity_alpha;
  c.pbuffer_num = id.pbuffer_num;
  c.pbuffer_size = id.pbuffer_size;
  c.num_weight_candidates = id.num_weight_candidates;
  // a budget of exactly total_iters iterations gives back total_iters (floor of an exact product)
  c.schedule = pgmorl_evolution::makeSchedule(
      static_cast<double>(id.total_iters) * id.steps_per_env * id.num_envs, id.steps_per_env, id.num_envs,
      id.warmup_iters, id.update_iter,
      id.num_tasks > 0 ? std::max(1, static_cast<int>(num_roots / static_cast<std::size_t>(id.num_tasks))) : 1);
  c.selection_threads = 1;
  return c;
}

// The run's own selector, keeping what its last call reported: with 3 or more objectives the
// candidate weights come from the run's random stream at that moment, so only the selection itself
// can say which it drew.
class RecordingSelector : public pgmorl_evolution::Selector {
 public:
  explicit RecordingSelector(std::shared_ptr<const Selector> inner) : inner_(std::move(inner)) {}
  pgmorl_evolution::Algorithm algorithm() const override { return inner_->algorithm(); }
  std::vector<Task> select(const pgmorl_evolution::SelectionInput& in, std::mt19937_64& rng,
                           pgmorl_evolution::SelectionReport& report) const override {
    auto tasks = inner_->select(in, rng, report);
    *last_ = report;
    return tasks;
  }
  const pgmorl_evolution::SelectionReport& last() const { return *last_; }
  // called before each stage, so that a stage without a selection call reports nothing
  void clear() { *last_ = pgmorl_evolution::SelectionReport{}; }

 private:
  std::shared_ptr<const Selector> inner_;
  std::shared_ptr<pgmorl_evolution::SelectionReport> last_ = std::make_shared<pgmorl_evolution::SelectionReport>();
};

void writeStage(const std::string& dir, const Evolution& evo, const std::vector<Task>& tasks,
                const pgmorl_evolution::SelectionReport& drawn) {
  makeDir(dir);
  const int m = evo.config().obj_dim;
  {
    OutFile f(dir + "/graph.csv");
    f << "node,parent" << header("w_", m) << header("f_", m) << '\n';
    const auto& nodes = evo.graph().nodes();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      f << i << ',' << nodes[i].parent;
      row(f, nodes[i].weight);
      row(f, nodes[i].objectives);
      f << '\n';
    }
    f.commit();
  }
  {
    OutFile f(dir + "/population.csv");
    f << "policy_id,node" << header("f_", m) << '\n';
    for (const auto& mem : evo.population()) {
      f << mem.policy_id << ',' << mem.node;
      row(f, mem.objectives);
      f << '\n';
    }
    f.commit();
  }
  {
    OutFile f(dir + "/archive.csv");
    f << "policy_id" << header("f_", m) << '\n';
    for (const auto& e : evo.archive().entries()) {
      f << e.id;
      row(f, e.objectives);
      f << '\n';
    }
    f.commit();
  }
  {
    OutFile f(dir + "/tasks.csv");
    f << "index,parent_policy,parent_node,iterations" << header("w_", m) << header("p_", m) << '\n';
    for (const auto& t : tasks) {
      f << t.index << ',' << t.parent_policy << ',' << t.parent_node << ',' << t.iterations;
      row(f, t.weight);
      if (t.prediction.size() == static_cast<std::size_t>(m))
        row(f, t.prediction);
      else
        for (int j = 0; j < m; ++j) f << ',';
      f << '\n';
    }
    f.commit();
  }
  const auto& cfg = evo.config();
  if (pgmorl_evolution::predictionGuided(cfg.algorithm) && !tasks.empty()) {
    OutFile f(dir + "/candidates.csv");
    f << "member,node,status" << header("w_", m) << header("p_", m) << '\n';
    const auto& pop = evo.population();
    for (const auto& c : drawn.candidates) {
      const auto i = static_cast<std::size_t>(c.member);
      f << i << ',' << pop[i].node << ',' << static_cast<int>(drawn.fit_status[i]);
      row(f, c.weight);
      row(f, c.prediction);
      f << '\n';
    }
    f.commit();
  }
}

}  // namespace

int main(int argc, char** argv) {
  // the checkpoint does not record the prediction fit: the configs' default unless told otherwise
  pgmorl_evolution::FitMethod fit = pgmorl_evolution::FitMethod::kReferenceTrf;
  if (argc == 4) {
    const std::string opt = argv[3];
    if (opt == "--fit=reference_trf") {
      --argc;
    } else if (opt == "--fit=multistart") {
      fit = pgmorl_evolution::FitMethod::kMultiStart;
      --argc;
    }
  }
  if (argc != 3 || std::string(argv[1]) == "--help" || std::string(argv[1]) == "-h") {
    std::cerr << "usage: pgmorl_history CHECKPOINT OUT_DIR [--fit=reference_trf|--fit=multistart]\n"
                 "  writes the optimisation graph, population, archive and chosen tasks of every stage;\n"
                 "  --fit: the run's evolution/prediction_fit (default reference_trf, the configs' default)\n";
    return argc == 2 ? 0 : 2;
  }
  const std::string out = argv[2];
  try {
    const Checkpoint c = pgmorl_evolution::loadCheckpoint(argv[1]);
    EvolutionConfig cfg = configOf(c.identity, c.root_ids.size());
    cfg.prediction.fit = fit;
    Evolution evo(cfg);
    auto recorder = std::make_shared<RecordingSelector>(pgmorl_evolution::makeSelector(cfg.algorithm));
    evo.setSelector(recorder);
    makeDir(out);
    {
      OutFile f(out + "/run.txt");
      const auto& id = c.identity;
      f << "problem " << id.problem << "\nalgorithm " << id.algorithm << "\nseed " << id.seed << "\nobj_dim "
        << id.obj_dim << "\nnum_tasks " << id.num_tasks << "\ndelta_weight " << id.delta_weight << "\nsparsity_alpha " << id.sparsity_alpha
        << "\nnum_weight_candidates " << id.num_weight_candidates << "\npbuffer_num " << id.pbuffer_num
        << "\npbuffer_size " << id.pbuffer_size << "\nstages " << c.stages.size() << '\n';
      f.commit();
    }
    OutFile summary(out + "/stages.csv");
    summary << "stage,archive,population,candidates,raising_predictions,tasks\n";
    std::vector<std::size_t> stalled;
    std::vector<Task> tasks = evo.start(c.root_ids, c.root_objectives);
    for (std::size_t s = 0; s < c.stages.size(); ++s) {
      if (tasks.empty()) throw std::invalid_argument("the checkpoint has more stages than its schedule");
      recorder->clear();
      tasks = evo.finishStage(c.stages[s]);
      const auto& rep = recorder->last();
      writeStage(out + "/" + std::to_string(s), evo, tasks, rep);
      summary << s << ',' << evo.archive().size() << ',' << evo.population().size() << ',' << rep.candidates.size()
              << ',';
      if (rep.raising_predictions >= 0) summary << rep.raising_predictions;
      summary << ',' << tasks.size() << '\n';
      if (rep.raising_predictions == 0 && !tasks.empty()) stalled.push_back(s);
    }
    summary.commit();
    // The snapshots alone fix the archive; the chosen tasks fix the graph's weights. A run made with
    // other selection settings (e.g. the other prediction fit) gives its population members other
    // producing weights than the checkpoint stored for them.
    std::size_t checked = 0;
    for (const auto& mem : evo.population()) {
      for (const auto& pol : c.policies) {
        if (pol.id != mem.policy_id || pol.weight.empty()) continue;
        const auto w = pgmorl_evolution::sumNormalized(evo.graph().node(mem.node).weight);
        const auto v = pgmorl_evolution::sumNormalized(pol.weight);
        for (std::size_t k = 0; k < w.size(); ++k)
          if (std::fabs(w[k] - v[k]) > 1e-9)
            throw std::invalid_argument("the replay does not reproduce the run: policy " + std::to_string(pol.id) +
                                        " was produced with another weight (was the run made with the other "
                                        "prediction fit, see --fit, or by a pgmorl version whose fit differs?)");
        ++checked;
      }
    }
    if (checked == 0 && !evo.population().empty())
      std::cerr << "pgmorl_history: warning: the checkpoint holds no population weights to verify the replay\n";
    std::cout << "pgmorl_history: " << c.stages.size() << " stages of " << c.identity.problem << " / "
              << c.identity.algorithm << " seed " << c.identity.seed << " written to " << out << '\n';
    if (!stalled.empty()) {
      std::cout << "pgmorl_history: no prediction would raise the archive's hypervolume at " << stalled.size()
                << " stage(s):";
      for (std::size_t s : stalled) std::cout << ' ' << s;
      std::cout << " (see stages.csv)\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "pgmorl_history: " << e.what() << '\n';
    return 2;
  }
  return 0;
}
