#include "shot/ninja_plan.h"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/file_bytes.h"

namespace fs = std::filesystem;

namespace charmix {
namespace {

// A path in a ninja build line: '$', ' ' and ':' need '$' escapes.
std::string ninjaPath(const std::string& p) {
  std::string s;
  for (char c : p) {
    if (c == '$' || c == ' ' || c == ':') s += '$';
    s += c;
  }
  return s;
}

// One shell word inside a ninja command (where '$' itself must be doubled).
std::string shellWord(const std::string& w) {
  bool plain = !w.empty();
  for (char c : w)
    if (!(isalnum(static_cast<unsigned char>(c)) || std::string("/._-+=:,#").find(c) != std::string::npos)) plain = false;
  std::string q;
  if (plain) q = w;
  else {
    q = "'";
    for (char c : w) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    q += "'";
  }
  std::string s;
  for (char c : q) s += c == '$' ? std::string("$$") : std::string(1, c);
  return s;
}

std::string command(const std::vector<std::string>& words) {
  std::string s;
  for (const std::string& w : words) s += (s.empty() ? "" : " ") + shellWord(w);
  return s;
}

std::string list(const std::vector<std::string>& paths) {
  std::string s;
  for (const std::string& p : paths) s += " " + ninjaPath(p);
  return s;
}

// A .gltf names its buffers and images by URI, a RigNet .obj has its _rig.txt: they are
// inputs of segmenting it too (and pose reads the clips from it), so editing them re-runs
// the graph.
std::vector<std::string> characterFiles(const std::string& character) {
  std::vector<std::string> files{character};
  fs::path p = character;
  if (p.extension() == ".obj") {  // RigNet: the skeleton is a sibling text file
    fs::path rig = p.parent_path() / (p.stem().string() + "_rig.txt");
    if (fs::is_regular_file(rig)) files.push_back(rig.string());
  }
  if (p.extension() != ".gltf") return files;
  try {
    std::ifstream in(character);
    nlohmann::json j = nlohmann::json::parse(in);
    for (const char* arr : {"buffers", "images"})
      if (j.contains(arr))
        for (const auto& b : j[arr])
          if (b.contains("uri") && b["uri"].is_string()) {
            std::string uri = b["uri"];
            if (uri.rfind("data:", 0) == 0 || uri.find("%") != std::string::npos) continue;
            fs::path f = (p.parent_path() / uri).lexically_normal();
            if (fs::is_regular_file(f)) files.push_back(f.string());
          }
  } catch (const std::exception&) {
    // an unreadable .gltf is the segment stage's error to report, with its own message
  }
  return files;
}

// A path in a Makefile target or prerequisite list.
std::string makePath(const std::string& p) {
  std::string s;
  for (char c : p) {
    if (c == ' ' || c == ':' || c == '#') s += '\\';
    if (c == '$') s += '$';
    s += c;
  }
  return s;
}

struct Edge {
  std::vector<std::string> outputs, inputs, implicit;
  std::string cmd, desc;
};

}  // namespace

std::string executableDir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw ConfigError("cannot find the running executable (/proc/self/exe): " + ec.message());
  return exe.parent_path().string();
}

Plan planShot(const Shot& shot, const PlanSettings& ps) {
  Plan plan;
  const std::string B = "build/" + shot.name;
  plan.buildDir = B;
  plan.ninjaPath = B + "/build.ninja";
  auto exe = [&](const std::string& stage) { return (fs::path(ps.binDir) / ("charmix-" + stage)).string(); };
  std::vector<Edge> edges;

  // Per character: segment, then voxelize at the shot's resolution.
  struct Side {
    std::string name, file, rig, rest, parts;
    std::vector<std::string> files;
  };
  Side sides[2] = {{"source", shot.source, "", "", "", {}}, {"target", shot.target, "", "", "", {}}};
  for (Side& s : sides) {
    std::string dir = B + "/" + s.name;
    s.rig = dir + "/rig.json";
    s.rest = dir + "/rest.ply";
    s.parts = dir + "/parts.vdb";
    s.files = characterFiles(s.file);
    edges.push_back({{s.rig, s.rest, dir + "/parts.png"}, {s.file},
                     std::vector<std::string>(s.files.begin() + 1, s.files.end()),
                     command({exe("segment"), s.file, "-o", dir, "--quiet"}), "segment " + s.name});
    edges.back().implicit.push_back(exe("segment"));
    edges.push_back({{s.parts}, {s.rig}, {s.rest, exe("voxelize")},
                     command({exe("voxelize"), s.rig, "-o", s.parts, "--resolution",
                              std::to_string(shot.voxelResolution), "--quiet"}),
                     "voxelize " + s.name});
  }
  const Side& S = sides[0];
  const Side& T = sides[1];

  // Per pair: the correspondence (automatic or the user's file), then the unified rig.
  std::string corr = shot.correspondence;
  if (corr.empty()) {
    corr = B + "/correspondence.json";
    std::vector<std::string> words{exe("correspond"), S.rig, T.rig, "-o", corr, "--image", B + "/correspondence.png",
                                   "--force", "--quiet"};
    Edge e{{corr, B + "/correspondence.png"}, {S.rig, T.rig}, {exe("correspond")}, "", "correspond"};
    if (!shot.edits.empty()) {
      words.push_back("--edit");
      words.push_back(shot.edits);
      e.inputs.push_back(shot.edits);
    }
    e.cmd = command(words);
    edges.push_back(e);
  }
  const std::string unified = B + "/unified.json";
  // The unified rig's topology is the same for every t; blend re-places it at each frame's t.
  edges.push_back({{unified, B + "/unified_rig.glb"}, {corr, S.rig, T.rig}, {exe("unify")},
                   command({exe("unify"), corr, "--source", S.rig, "--target", T.rig, "--t", "0.5", "-o", unified,
                            "--export-rig", B + "/unified_rig.glb", "--quiet"}),
                   "unify"});

  // Per frame: pose, blend at the frame's t, render.
  for (int f = shot.frameStart; f <= shot.frameEnd; ++f) {
    char num[16];
    std::snprintf(num, sizeof num, "%04d", f);
    const std::string pose = B + "/frames/pose." + num + ".json";
    const std::string vdb = B + "/frames/blend." + num + ".vdb";
    const std::string ply = B + "/frames/blend." + num + ".ply";
    const std::string exr = shot.framePath(f);
    const std::string t = formatT(shot.t.at(f));

    // pose reads the clip from the original characters (or the rig file) through the rigs.
    std::vector<std::string> words{exe("pose"), unified, "--frame",
                                   std::to_string(shot.poseFrame >= 0 ? shot.poseFrame : f), "--fps",
                                   formatT(shot.fps), "-o", pose, "--quiet"};
    if (!shot.clip.empty()) {
      words.push_back("--clip");
      words.push_back(shot.clip);
      if (!shot.loop) words.push_back("--no-loop");
      if (shot.rootMotion != "keep") {
        words.push_back("--root-motion");
        words.push_back(shot.rootMotion);
      }
    }
    Edge pe{{pose}, {unified}, {S.rig, T.rig, exe("pose")}, command(words), std::string("pose ") + num};
    pe.implicit.insert(pe.implicit.end(), S.files.begin(), S.files.end());
    pe.implicit.insert(pe.implicit.end(), T.files.begin(), T.files.end());
    if (!shot.clipFile.empty()) pe.implicit.push_back(shot.clipFile);
    edges.push_back(pe);

    words = {exe("blend"), "--pose", pose, "--t", t, "--source-parts", S.parts, "--target-parts", T.parts,
             "--mode", shot.blendMode, "-o", vdb, "--mesh", ply, "--quiet"};
    if (shot.blendVoxelSize > 0) {
      words.push_back("--voxel-size");
      words.push_back(formatT(shot.blendVoxelSize));
    }
    edges.push_back({{vdb, ply}, {pose, S.parts, T.parts}, {unified, S.rig, T.rig, exe("blend")}, command(words),
                     std::string("blend ") + num + " t=" + t});

    words = {exe("render"), ply, "-o", exr, "--width", std::to_string(shot.width), "--height",
             std::to_string(shot.height), "--spp", std::to_string(shot.spp), "--material", shot.material,
             "--frame", std::to_string(f), "--t", t, "--source", fs::path(shot.source).stem().string(),
             "--target", fs::path(shot.target).stem().string(), "--quiet"};
    const ShotCamera& c = shot.camera;
    if (c.kind == ShotCamera::Fixed) {
      auto v = [](const std::array<double, 3>& a) {
        return formatT(a[0]) + "," + formatT(a[1]) + "," + formatT(a[2]);
      };
      words.insert(words.end(), {"--camera-position", v(c.position), "--look-at", v(c.lookAt), "--fov", formatT(c.fov)});
    } else {
      words.insert(words.end(), {"--azimuth", formatT(c.azimuth), "--elevation", formatT(c.elevation)});
      if (c.kind == ShotCamera::Turntable)
        words.insert(words.end(), {"--turntable", std::to_string(c.turntableFrames)});
    }
    Edge re{{exr}, {ply}, {exe("render")}, "", std::string("render ") + num};
    if (shot.preview) {
      words.push_back("--preview");
      words.push_back(shot.framePath(f, ".png"));
      re.outputs.push_back(shot.framePath(f, ".png"));
    }
    re.cmd = command(words);
    edges.push_back(re);
    plan.frames.push_back(exr);
  }

  std::ostringstream o;
  o << "# Planned by charmix-shot from " << ps.shotPath << " (shot '" << shot.name << "'); do not edit:\n"
    << "# edit the shot and re-run, or let ninja re-plan when the shot changes.\n"
    << "# Run from this folder's grandparent: ninja -f " << plan.ninjaPath << " [-j N] [TARGET]\n\n"
    << "ninja_required_version = 1.10\n"
    << "builddir = " << ninjaPath(B) << "\n\n"
    << "rule stage\n  command = $cmd\n  description = $desc\n\n";
  // Re-plan when the shot changes, with the same overrides.
  std::vector<std::string> replan{exe("shot"), "plan", ps.shotPath, "--quiet"};
  for (const std::string& s : ps.overrides) {
    replan.push_back("--set");
    replan.push_back(s);
  }
  o << "rule plan\n  command = " << command(replan) << "\n  description = re-plan " << shot.name
    << "\n  generator = 1\n\n"
    << "build " << ninjaPath(plan.ninjaPath) << ": plan " << ninjaPath(fs::absolute(ps.shotPath).lexically_normal().string())
    << " | " << ninjaPath(exe("shot")) << "\n\n";
  for (const Edge& e : edges) {
    o << "build" << list(e.outputs) << ": stage" << list(e.inputs);
    if (!e.implicit.empty()) o << " |" << list(e.implicit);
    o << "\n  cmd = " << e.cmd << "\n  desc = " << e.desc << "\n";
  }
  o << "\nbuild frames: phony" << list(plan.frames) << "\ndefault frames\n";
  plan.ninja = o.str();

  // The same edges for make: grouped targets (&:, GNU make 4.3) for multi-output stages,
  // and a command stamp per edge standing in for ninja's command log.
  plan.makefilePath = B + "/Makefile";
  std::ostringstream m;
  m << "# Planned by charmix-shot from " << ps.shotPath << " (shot '" << shot.name << "'); do not edit.\n"
    << "# Run from this folder's grandparent: make -f " << plan.makefilePath << " [-j N] [TARGET]\n"
    << "# Re-run charmix-shot plan after editing the shot (this file does not re-plan itself).\n\n"
    << ".DELETE_ON_ERROR:\n.PHONY: frames\nframes:";
  for (const std::string& f : plan.frames) m << " " << makePath(f);
  m << "\n\n";
  for (const Edge& e : edges) {
    // Named after the edge's first output, so re-planning another frame range keeps the stamps.
    std::string id = e.outputs[0];
    for (char& c : id)
      if (c == '/' || c == ' ' || c == ':' || c == '#' || c == '$') c = '_';
    const std::string stamp = B + "/commands/" + id + ".cmd";
    plan.commandStamps.push_back({stamp, e.cmd + "\n"});
    std::string dirs;
    for (const std::string& out : e.outputs) {
      std::string d = fs::path(out).parent_path().string();
      if (!d.empty() && dirs.find(" " + shellWord(d) + " ") == std::string::npos) dirs += " " + shellWord(d) + " ";
    }
    for (size_t i = 0; i < e.outputs.size(); ++i) m << (i ? " " : "") << makePath(e.outputs[i]);
    m << (e.outputs.size() > 1 ? " &:" : ":");
    for (const std::string& in : e.inputs) m << " " << makePath(in);
    for (const std::string& in : e.implicit) m << " " << makePath(in);
    m << " " << makePath(stamp) << "\n\t@echo '" << e.desc << "'\n\t@mkdir -p" << dirs << "\n\t" << e.cmd << "\n";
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
    if (!in.is_open() || old != cmd) writeFileAtomic(path, cmd);  // unchanged: keep its time, make skips the edge
  }
  writeFileAtomic(plan.makefilePath, plan.makefile);
  writeFileAtomic(plan.ninjaPath, plan.ninja);
  return plan;
}

}  // namespace charmix
