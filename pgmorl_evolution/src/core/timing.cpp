#include "pgmorl_evolution/timing.h"

#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "pgmorl/atomic_file.h"

namespace pgmorl_evolution {

namespace {
const char* const kHeader =
    "stage,stage_start,stage_seconds,selection_seconds,checkpoint_seconds,end_seconds,task,learner,sent_at,"
    "returned_at,env_steps,wall,setup,rollout,sim_rollout,physics,policy,update,eval,sim_eval,feedback,eval_steps,"
    "wide_rollouts";
constexpr int kColumns = 23;

std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}
}  // namespace

void appendStageTiming(const std::string& path, const StageTiming& s) {
  bool fresh = true;
  {
    std::ifstream in(path);
    fresh = !in.good() || in.peek() == std::ifstream::traits_type::eof();
  }
  // the stage's rows are appended by rewriting the file whole (pgmorl::appendFileAtomic): a full disk
  // or a kill leaves the previous stages' rows, never a half row
  std::ostringstream out;
  out.precision(9);
  if (fresh) out << kHeader << '\n';
  for (const auto& r : s.tasks) {
    if (r.learner.find(',') != std::string::npos)
      throw std::runtime_error("appendStageTiming: learner name '" + r.learner + "' contains a comma");
    const TaskTiming& t = r.t;
    out << s.stage << ',' << s.start << ',' << s.seconds << ',' << s.selection << ',' << s.checkpoint << ',' << s.end
        << ',' << r.task << ',' << r.learner << ',' << r.sent_at << ',' << r.returned_at << ',' << r.env_steps << ','
        << t.wall << ',' << t.setup << ',' << t.rollout << ',' << t.sim_rollout << ',' << t.physics << ',' << t.policy
        << ',' << t.update << ',' << t.eval << ',' << t.sim_eval << ',' << t.feedback << ',' << t.eval_steps << ','
        << t.wide_rollouts << '\n';
  }
  try {
    pgmorl::appendFileAtomic(path, out.str());
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(std::string("appendStageTiming: ") + e.what());
  }
}

std::vector<StageTiming> readStageTimings(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("readStageTimings: cannot open " + path);
  std::string line;
  if (!std::getline(in, line) || line != kHeader)
    throw std::runtime_error("readStageTimings: " + path + " does not start with the timing header");
  std::vector<StageTiming> out;
  int lineno = 1;
  while (std::getline(in, line)) {
    ++lineno;
    if (line.empty()) continue;
    const std::vector<std::string> c = splitCsv(line);
    const std::string where = path + " line " + std::to_string(lineno);
    if (static_cast<int>(c.size()) != kColumns)
      throw std::runtime_error("readStageTimings: " + where + " has " + std::to_string(c.size()) + " fields, expected " +
                               std::to_string(kColumns));
    auto num = [&](int i) {
      try {
        std::size_t used = 0;
        const double v = std::stod(c[i], &used);
        if (used != c[i].size()) throw std::invalid_argument("trailing");
        return v;
      } catch (const std::exception&) {
        throw std::runtime_error("readStageTimings: " + where + ": field " + std::to_string(i + 1) + " '" + c[i] +
                                 "' is not a number");
      }
    };
    const int stage = static_cast<int>(num(0));
    const double start = num(1);
    if (out.empty() || out.back().stage != stage || out.back().start != start) {
      StageTiming s;
      s.stage = stage;
      s.start = start;
      s.seconds = num(2);
      s.selection = num(3);
      s.checkpoint = num(4);
      s.end = num(5);
      out.push_back(s);
    }
    StageTiming::TaskRow r;
    r.task = static_cast<int>(num(6));
    r.learner = c[7];
    r.sent_at = num(8);
    r.returned_at = num(9);
    r.env_steps = static_cast<uint64_t>(num(10));
    r.t = {num(11), num(12), num(13), num(14), num(15), num(16), num(17), num(18), num(19), num(20),
           static_cast<uint64_t>(num(21)), static_cast<uint32_t>(num(22))};
    out.back().tasks.push_back(r);
  }
  return out;
}

TimingSummary summarizeTiming(const std::vector<StageTiming>& stages) {
  TimingSummary m;
  std::set<std::string> seen;
  double first = 0.0, last = 0.0;
  for (const StageTiming& s : stages) {
    if (m.stages == 0) first = s.start;
    last = std::max(last, s.start + s.seconds + s.end);
    ++m.stages;
    m.selection += s.selection;
    m.checkpoint += s.checkpoint;
    std::map<std::string, double> busy;
    for (const auto& r : s.tasks) {
      if (r.learner.empty() || r.sent_at < 0 || r.returned_at < 0) continue;  // dropped: no learner's time
      ++m.tasks;
      seen.insert(r.learner);
      const TaskTiming& t = r.t;
      const double span = r.returned_at - r.sent_at;
      busy[r.learner] += span;
      m.env_steps += r.env_steps;
      m.eval_steps += t.eval_steps;
      m.wide_rollouts += t.wide_rollouts;
      m.physics += t.physics;
      m.policy += t.policy;
      m.sim_other += t.sim_rollout - t.physics - t.policy;
      m.rollout_transport += t.rollout - t.sim_rollout;
      m.update += t.update;
      m.sim_eval += t.sim_eval;
      m.eval_transport += t.eval - t.sim_eval;
      m.feedback += t.feedback;
      m.setup += t.setup;
      m.learner_other += t.wall - (t.setup + t.rollout + t.update + t.eval + t.feedback);
      m.dispatch += span - t.wall;
    }
    // every learner known by now had the whole stage and its end
    for (const std::string& name : seen) {
      const auto it = busy.find(name);
      const double b = it == busy.end() ? 0.0 : it->second;
      m.idle_in_stage += std::max(0.0, s.seconds - b);
      m.stage_end += s.end;
      m.learner_seconds += std::max(s.seconds, b) + s.end;
    }
  }
  m.learners = static_cast<int>(seen.size());
  m.run_seconds = m.stages > 0 ? last - first : 0.0;
  return m;
}

}  // namespace pgmorl_evolution
