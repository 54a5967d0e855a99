#include "shot/ninja_plan.h"

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "shot/plan_text.h"

namespace fs = std::filesystem;

namespace charmix {
namespace {

std::string command(const std::vector<std::string>& argv) {
  return ninjaValue(shellCommand(argv));
}

std::string list(const std::vector<std::string>& paths) {
  std::string s;
  for (const std::string& p : paths) s += " " + ninjaPath(p);
  return s;
}

}  // namespace

Plan planShot(const Shot& shot, const PlanSettings& ps) {
  Plan plan;
  plan.graph = planSteps(shot, ps);
  const ShotPlan& g = plan.graph;
  const std::string& B = g.buildDir;
  plan.buildDir = B;
  plan.ninjaPath = B + "/build.ninja";
  plan.frames = g.frames;
  plan.video = g.video;
  plan.contactSheet = g.contactSheet;
  const std::string shotExe = (fs::path(ps.binDir) / "charmix-shot").string();
  // The shot's own path and the --set values reach the re-plan edge and the comments.
  const std::string shotAbs = fs::absolute(ps.shotPath).lexically_normal().string();
  if (std::string why = unplannablePath(shotAbs); !why.empty())
    throw InputError(visibleText(ps.shotPath), "", "its path " + why);
  for (const std::string& o : ps.overrides)
    if (std::string why = unplannableWord(o); !why.empty())
      throw InputError(visibleText(ps.shotPath), "--set " + visibleText(o), "the value " + why);

  std::ostringstream o;
  o << "# Planned by charmix-shot from " << ps.shotPath << " (shot '" << shot.name
    << "'); do not edit:\n"
    << "# edit the shot and re-run, or let ninja re-plan when the shot changes.\n"
    << "# Run from this folder's grandparent: ninja -f " << plan.ninjaPath << " [-j N] [TARGET]\n\n"
    << "ninja_required_version = 1.10\n"
    << "builddir = " << ninjaPath(B) << "\n\n"
    << "rule stage\n  command = $cmd\n  description = $desc\n\n";
  // Re-plan when the shot changes, with the same overrides.
  std::vector<std::string> replan{shotExe, "plan", ps.shotPath, "--quiet"};
  for (const std::string& s : ps.overrides) replan.insert(replan.end(), {"--set", s});
  o << "rule plan\n  command = " << command(replan) << "\n  description = re-plan " << shot.name
    << "\n  generator = 1\n\n"
    << "build " << ninjaPath(plan.ninjaPath) << ": plan "
    << ninjaPath(shotAbs) << " | "
    << ninjaPath(shotExe) << "\n\n";
  for (const PlanStep& e : g.steps) {
    o << "build" << list(e.outputs) << ": stage" << list(e.inputs);
    if (!e.implicit.empty()) o << " |" << list(e.implicit);
    o << "\n  cmd = " << command(e.argv) << "\n  desc = " << ninjaValue(e.description) << "\n";
  }
  o << "\nbuild frames: phony" << list(g.frames) << "\nbuild video: phony " << ninjaPath(g.video)
    << "\nbuild contact_sheet: phony " << ninjaPath(g.contactSheet)
    << "\nbuild all: phony frames video contact_sheet\ndefault all\n";
  plan.ninja = o.str();

  // The same edges for make: grouped targets (&:, GNU make 4.3) for multi-output stages,
  // and a command stamp per edge standing in for ninja's command log.
  plan.makefilePath = B + "/Makefile";
  std::ostringstream m;
  m << "# Planned by charmix-shot from " << ps.shotPath << " (shot '" << shot.name
    << "'); do not edit.\n"
    << "# Run from this folder's grandparent: make -f " << plan.makefilePath << " [-j N] [TARGET]\n"
    << "# Re-run charmix-shot plan after editing the shot (this file does not re-plan itself).\n\n"
    << ".DELETE_ON_ERROR:\n.PHONY: all frames video contact_sheet\nall: frames video "
       "contact_sheet\nframes:";
  for (const std::string& f : g.frames) m << " " << makePath(f);
  m << "\nvideo: " << makePath(g.video) << "\ncontact_sheet: " << makePath(g.contactSheet)
    << "\n\n";
  for (const PlanStep& e : g.steps) {
    // Named after the edge's first output, so re-planning another frame range keeps the stamps.
    std::string id = e.outputs[0];
    for (char& c : id)
      if (!isalnum(static_cast<unsigned char>(c)) && c != '.' && c != '-') c = '_';
    const std::string stamp = B + "/commands/" + id + ".cmd";
    const std::string cmd = command(e.argv);
    plan.commandStamps.push_back({stamp, cmd + "\n"});
    for (size_t i = 0; i < e.outputs.size(); ++i) m << (i ? " " : "") << makePath(e.outputs[i]);
    m << (e.outputs.size() > 1 ? " &:" : ":");
    for (const std::string& in : e.inputs) m << " " << makePath(in);
    for (const std::string& in : e.implicit) m << " " << makePath(in);
    m << " " << makePath(stamp) << "\n\t@" << makeRecipe(shellCommand({"echo", e.description}))
      << "\n";
    std::vector<std::string> mkdir{"mkdir", "-p"};
    const std::vector<std::string> dirs = outputFolders(e);
    mkdir.insert(mkdir.end(), dirs.begin(), dirs.end());
    if (!dirs.empty()) m << "\t@" << makeRecipe(shellCommand(mkdir)) << "\n";
    m << "\t" << makeRecipe(shellCommand(e.argv)) << "\n";
  }
  plan.makefile = m.str();
  return plan;
}

Plan writePlan(const Shot& shot, const PlanSettings& settings) {
  Plan plan = planShot(shot, settings);
  std::error_code ec;
  fs::create_directories(plan.buildDir, ec);
  if (ec) throw IoError(plan.buildDir, "cannot create the folder: " + ec.message());
  fs::create_directories(plan.buildDir + "/commands", ec);
  if (ec) throw IoError(plan.buildDir + "/commands", "cannot create the folder: " + ec.message());
  // Stamps first: a Makefile never names a stamp that is not there.
  for (const auto& [path, cmd] : plan.commandStamps) {
    std::ifstream in(path, std::ios::binary);
    std::string old((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!in.is_open() || old != cmd) {  // unchanged: keep its time, make skips the edge
      // Not synced: a stamp lost in a crash only re-runs its edge, and a fsync per stamp
      // was most of planning a long shot.
      AtomicFile f(path);
      f.write(cmd, false);
      f.commit();
    }
  }
  writeFileAtomic(plan.makefilePath, plan.makefile);
  writeFileAtomic(plan.ninjaPath, plan.ninja);
  return plan;
}

}  // namespace charmix
