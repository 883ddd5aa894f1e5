// Reference-compatible per-stage text output (implementation_facts §11.1).
#include "pgmorl_evolution/output.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "pgmorl/front_io.h"

namespace pgmorl_evolution {

namespace {

std::ofstream openOut(const std::filesystem::path& p) {
  std::error_code ec;
  std::filesystem::create_directories(p.parent_path(), ec);
  if (ec) throw std::runtime_error("writeStageFiles: cannot create " + p.parent_path().string() + ": " + ec.message());
  std::ofstream out(p);
  if (!out) throw std::runtime_error("writeStageFiles: cannot write " + p.string());
  return out;
}

void closeChecked(std::ofstream& out, const std::filesystem::path& p) {
  out.close();
  if (!out) throw std::runtime_error("writeStageFiles: write failed for " + p.string());
}

void writeFrontFile(const std::filesystem::path& p, const pgmorl::Front& f) {
  std::ofstream out = openOut(p);
  pgmorl::writeFront(out, f, 6);
  closeChecked(out, p);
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
    std::ofstream out = openOut(p);
    out << evo.graph().size() << '\n';
    for (const GraphNode& n : evo.graph().nodes()) {
      out << joined(n.weight) << ';' << joined(n.objectives) << ';' << n.parent << '\n';
    }
    out << evo.population().size() << '\n';
    for (const Member& m : evo.population()) out << m.node << '\n';
    closeChecked(out, p);
  }
  pgmorl::Front elites, weights, predictions;
  for (const Task& t : evo.tasks()) {
    elites.push_back(evo.graph().node(t.parent_node).objectives);
    weights.push_back(t.weight);
    if (!t.prediction.empty()) predictions.push_back(t.prediction);
  }
  writeFrontFile(dir / "elites" / "elites.txt", elites);
  writeFrontFile(dir / "elites" / "weights.txt", weights);
  if (evo.config().algorithm == Algorithm::kPgmorl) writeFrontFile(dir / "elites" / "predictions.txt", predictions);
  writeFrontFile(dir / "elites" / "offsprings.txt", evo.lastSnapshots());
  return dir.string();
}

}  // namespace pgmorl_evolution
