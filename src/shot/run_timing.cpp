#include "shot/run_timing.h"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace charmix {

double RunTiming::jobSeconds() const {
  double s = 0;
  for (const StageTiming& st : stages) s += st.seconds;
  return s;
}

RunTiming readNinjaTiming(const ShotPlan& plan, const std::string& ninjaLog, int64_t sinceNs) {
  RunTiming rt;
  std::map<std::string, size_t> stepOf;  // output -> step index
  for (size_t i = 0; i < plan.steps.size(); ++i)
    for (const std::string& out : plan.steps[i].outputs) stepOf[out] = i;
  std::ifstream in(ninjaLog);
  std::string line;
  // Later lines for an output supersede earlier ones (ninja appends; it recompacts rarely).
  struct Entry {
    long start, end;
  };
  std::map<size_t, Entry> ran;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream w(line);
    long start = 0, end = 0;
    long long mtime = 0;
    std::string out;
    if (!(w >> start >> end >> mtime) || !std::getline(w >> std::ws, out)) continue;
    out = out.substr(0, out.rfind('\t'));
    auto it = stepOf.find(out);
    if (it == stepOf.end()) continue;
    if (mtime < sinceNs) continue;  // built by an earlier run
    ran[it->second] = {start, end};
  }
  std::map<std::string, StageTiming> byStage;
  std::vector<std::string> order;
  std::map<std::string, std::pair<long, long>> window;
  for (const auto& [step, e] : ran) {
    const std::string& stage = plan.steps[step].stage;
    StageTiming& st = byStage[stage];
    if (st.edges == 0) {
      st.stage = stage;
      window[stage] = {e.start, e.end};
    }
    double s = (e.end - e.start) / 1000.0;
    st.edges += 1;
    st.seconds += s;
    st.longest = std::max(st.longest, s);
    window[stage].first = std::min(window[stage].first, e.start);
    window[stage].second = std::max(window[stage].second, e.end);
  }
  std::set<std::string> seen;
  for (const PlanStep& s : plan.steps)
    if (byStage.count(s.stage) && seen.insert(s.stage).second) {
      StageTiming st = byStage[s.stage];
      st.span = (window[s.stage].second - window[s.stage].first) / 1000.0;
      rt.stages.push_back(st);
    }
  return rt;
}

std::string timingMarkdown(const ShotPlan& plan, const RunTiming& t) {
  std::ostringstream o;
  char b[256];
  o << "# Timing of shot " << plan.shotName << "\n\n";
  std::snprintf(b, sizeof b,
                "Wall time %.1f s (planning %.2f s, ninja %.1f s) with %s; %.1f job-seconds over "
                "%zu stages.\n\n",
                t.planSeconds + t.wallSeconds, t.planSeconds, t.wallSeconds,
                t.jobs > 0 ? ("-j " + std::to_string(t.jobs)).c_str() : "ninja's default -j",
                t.jobSeconds(), t.stages.size());
  o << b;
  o << "Job seconds add up each edge's run time; edges run side by side under -j, so their sum\n"
       "exceeds the wall time. Span: the stage's first start to its last end.\n\n";
  o << "| stage | edges | job s | share | mean s | longest s | span s "
       "|\n|---|---:|---:|---:|---:|---:|---:|\n";
  const double total = t.jobSeconds();
  for (const StageTiming& s : t.stages) {
    std::snprintf(b, sizeof b, "| %s | %d | %.1f | %.0f%% | %.2f | %.2f | %.1f |\n",
                  s.stage.c_str(), s.edges, s.seconds, total > 0 ? 100 * s.seconds / total : 0.0,
                  s.edges ? s.seconds / s.edges : 0.0, s.longest, s.span);
    o << b;
  }
  return o.str();
}

}  // namespace charmix
