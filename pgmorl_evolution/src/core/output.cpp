// Reference-compatible per-stage text output.
#include "pgmorl_evolution/output.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "pgmorl/atomic_file.h"
#include "pgmorl/front_io.h"
#include "pgmorl/hypervolume.h"

namespace pgmorl_evolution {

namespace {

// Every stage file is formatted in memory and written whole (pgmorl::writeFileAtomic): a full disk
// or a kill leaves the previous stage's file or none, never a truncated one.
void makeParent(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error("writeStageFiles: cannot create " + p.parent_path().string() + ": " + ec.message());
}

void commit(pgmorl::AtomicFile& out) {
  try {
    out.commit();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("writeStageFiles: ") + e.what());
  }
}

void writeFrontFile(const std::filesystem::path& p, const pgmorl::Front& f) {
  makeParent(p);
  pgmorl::AtomicFile out(p.string());
  pgmorl::writeFront(out, f, 6);
  commit(out);
}

std::string joined(const std::vector<double>& v) {
  std::string s;
  char buf[64];
  for (std::size_t k = 0; k < v.size(); ++k) {
    std::snprintf(buf, sizeof(buf), "%.6f", v[k]);
    s += (k ? "," : "") + std::string(buf);
  }
  return s;
}

}  // namespace

std::string writeStageFiles(const std::string& root, const Evolution& evo) {
  const std::filesystem::path dir = std::filesystem::path(root) / std::to_string(evo.iterationsDone());
  writeFrontFile(dir / "ep" / "objs.txt", evo.archive().objectives());
  pgmorl::Front pop;
  for (const Member& m : evo.population()) pop.push_back(m.objectives);
  writeFrontFile(dir / "population" / "objs.txt", pop);
  {
    const auto p = dir / "population" / "optgraph.txt";
    makeParent(p);
    pgmorl::AtomicFile out(p.string());
    out << evo.graph().size() << '\n';
    for (const GraphNode& n : evo.graph().nodes()) {
      out << joined(n.weight) << ';' << joined(n.objectives) << ';' << n.parent << '\n';
    }
    out << evo.population().size() << '\n';
    for (const Member& m : evo.population()) out << m.node << '\n';
    commit(out);
  }
  pgmorl::Front elites, weights, predictions;
  for (const Task& t : evo.tasks()) {
    elites.push_back(evo.graph().node(t.parent_node).objectives);
    weights.push_back(t.weight);
    if (!t.prediction.empty()) predictions.push_back(t.prediction);
  }
  writeFrontFile(dir / "elites" / "elites.txt", elites);
  writeFrontFile(dir / "elites" / "weights.txt", weights);
  if (predictionGuided(evo.config().algorithm)) writeFrontFile(dir / "elites" / "predictions.txt", predictions);
  writeFrontFile(dir / "elites" / "offsprings.txt", evo.lastSnapshots());
  return dir.string();
}

std::string writeGapFillFiles(const std::string& root, const Run& run) {
  const Schedule& s = run.settings().evo.schedule;
  const std::filesystem::path dir = std::filesystem::path(root) / std::to_string(s.stageEnds().back() + s.gap_fill_iters);
  writeFrontFile(dir / "ep" / "objs.txt", run.evolution().archive().objectives());
  writeFrontFile(dir / "gap_fill" / "blends.txt", run.gapFill().evaluated);
  return dir.string();
}

void makeDirs(const std::string& path) {
  std::error_code ec;
  std::filesystem::create_directories(path, ec);
  if (ec || !std::filesystem::is_directory(path, ec))
    throw std::runtime_error("cannot create folder " + path + (ec ? ": " + ec.message() : ""));
}

OutputDirLock::OutputDirLock(const std::string& dir) {
  const std::string path = dir + "/.lock";
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open " + path + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {0};
    (void)!::pread(fd_, holder, sizeof holder - 1, 0);
    std::string pid(holder);
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    ::close(fd_);
    fd_ = -1;
    throw std::runtime_error(dir + " is in use by another run (pid " + pid + "); choose another output_dir");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  (void)!::ftruncate(fd_, 0);
  (void)!::pwrite(fd_, pid.data(), pid.size(), 0);
}

OutputDirLock::~OutputDirLock() {
  if (fd_ >= 0) ::close(fd_);
}

std::string checkpointPath(const std::string& dir) { return dir + "/checkpoint.bin"; }
std::string runSummaryPath(const std::string& dir) { return dir + "/run_summary.txt"; }

std::optional<Checkpoint> openRunDir(const std::string& dir, bool resume, bool overwrite) {
  std::error_code ec;
  const std::string checkpoint = checkpointPath(dir);
  const bool has_checkpoint = std::filesystem::exists(checkpoint, ec);
  if (!resume) {
    const bool finished = std::filesystem::exists(runSummaryPath(dir), ec);
    if ((has_checkpoint || finished) && !overwrite)
      throw std::invalid_argument(dir + " already holds " + (finished ? "a finished run" : "the checkpoint of a run") +
                                  ": pass resume:=true to continue it or overwrite:=true to start over (or choose "
                                  "another output_dir); nothing was changed");
    return std::nullopt;
  }
  if (!has_checkpoint) throw std::runtime_error("resume:=true but there is no checkpoint " + checkpoint);
  return loadCheckpoint(checkpoint);
}

void writeRunSummary(const std::string& path, const Run& run, const RunSummaryInfo& info) {
  const RunSettings& s = run.settings();
  pgmorl::AtomicFile f(path);
  const pgmorl::Front af = run.evolution().archive().objectives();
  f.precision(17);
  f << "problem " << s.problem << "\n"
    << "algorithm " << algorithmName(s.evo.algorithm) << "\n"
    << "seed " << s.evo.seed << "\n"
    << "profile " << info.profile << "\n"
    << "num_tasks " << s.evo.num_tasks << "\n"
    << "env_steps " << run.envSteps() << "\n"
    << "budget_env_steps " << run.budgetEnvSteps() << "\n"
    << "selected_env_steps " << run.selectedEnvSteps() << "\n"
    << "env_steps_per_iteration " << run.envStepsPerIteration() << "\n"
    << "wall_seconds " << info.wall_seconds << "\n"
    << "stages " << run.stagesDone() << "\n"
    << "archive_size " << af.size() << "\n"
    << "hypervolume " << pgmorl::hypervolume(af) << "\n"
    << "sparsity " << pgmorl::sparsity(af) << "\n"
    << "failed_tasks " << run.failedTasks() << "\n"
    << "lost_learners " << info.lost_learners << "\n";
  if (s.evo.schedule.gap_fill_iters > 0) {
    // what the gap filling did (pgmorl_plus/gap_fill_iterations); env_steps above include its steps
    const Run::GapFillCounts& g = run.gapFill();
    f << "gap_fill_candidates " << g.candidates << "\n"
      << "gap_fill_admitted " << g.admitted << "\n"
      << "gap_fill_env_steps " << g.env_steps << "\n";
  }
  f.commit();  // one rename: the summary is complete or absent
}

}  // namespace pgmorl_evolution
