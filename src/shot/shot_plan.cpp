#include "shot/shot_plan.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "io/exr_file.h"
#include "io/file_bytes.h"
#include "shot/plan_text.h"

namespace fs = std::filesystem;

namespace charmix {
namespace {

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
    const std::vector<unsigned char> bytes = readFileBytes(character);
    nlohmann::json j = nlohmann::json::parse(bytes.begin(), bytes.end());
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

std::string frameNumber(int f) {
  char num[16];
  std::snprintf(num, sizeof num, "%04d", f);
  return num;
}

// The render stage's camera flags for a shot camera.
std::vector<std::string> cameraWords(const ShotCamera& c) {
  if (c.kind == ShotCamera::Fixed) {
    auto v = [](const std::array<double, 3>& a) {
      return formatT(a[0]) + "," + formatT(a[1]) + "," + formatT(a[2]);
    };
    return {"--camera-position", v(c.position), "--look-at", v(c.lookAt), "--fov", formatT(c.fov)};
  }
  std::vector<std::string> w{"--azimuth", formatT(c.azimuth), "--elevation", formatT(c.elevation)};
  if (c.kind == ShotCamera::Turntable)
    w.insert(w.end(), {"--turntable", std::to_string(c.turntableFrames)});
  return w;
}

}  // namespace

std::string shellCommand(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& w : argv) {
    bool plain = !w.empty() && w[0] != '#';  // a leading '#' starts a comment
    for (char c : w)
      if (!(isalnum(static_cast<unsigned char>(c)) ||
            std::string("/._-+=:,#").find(c) != std::string::npos))
        plain = false;
    if (!s.empty()) s += ' ';
    if (plain) {
      s += w;
      continue;
    }
    s += '\'';
    for (char c : w) s += c == '\'' ? std::string("'\\''") : std::string(1, c);
    s += '\'';
  }
  return s;
}

std::vector<std::string> outputFolders(const PlanStep& step) {
  std::vector<std::string> dirs;
  for (const std::string& out : step.outputs) {
    std::string d = fs::path(out).parent_path().string();
    if (!d.empty() && std::find(dirs.begin(), dirs.end(), d) == dirs.end()) dirs.push_back(d);
  }
  return dirs;
}

std::string executableDir() {
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw ConfigError("cannot find the running executable (/proc/self/exe): " + ec.message());
  return exe.parent_path().string();
}

std::string findScriptDir(const std::string& binDir) {
  std::vector<fs::path> places{fs::path(binDir) / "../../../scripts",
                               fs::path(binDir) / "../share/charmix/scripts"};
#ifdef CHARMIX_SOURCE_SCRIPTS
  places.push_back(CHARMIX_SOURCE_SCRIPTS);
#endif
  std::string looked;
  for (const fs::path& p : places) {
    std::error_code ec;
    fs::path dir = fs::weakly_canonical(p, ec);
    if (!ec && fs::is_regular_file(dir / "png-to-mp4") &&
        fs::is_regular_file(dir / "contact-sheet"))
      return dir.string();
    looked += (looked.empty() ? "" : ", ") + p.lexically_normal().string();
  }
  throw ConfigError("cannot find scripts/png-to-mp4 and scripts/contact-sheet (looked in " +
                    looked + ")");
}

ShotPlan planSteps(const Shot& shot, const PlanSettings& ps) {
  ShotPlan plan;
  const std::string B = "build/" + shot.name;
  plan.shotName = shot.name;
  plan.buildDir = B;
  auto exe = [&](const std::string& stage) {
    return (fs::path(ps.binDir) / ("charmix-" + stage)).string();
  };
  const fs::path scripts =
      ps.scriptDir.empty() ? fs::path(ps.binDir).parent_path() / "scripts" : fs::path(ps.scriptDir);
  auto add = [&](StepKind kind, std::string stage, std::string id, std::vector<std::string> outputs,
                 std::vector<std::string> inputs, std::vector<std::string> implicit,
                 std::vector<std::string> argv, std::string description) -> PlanStep& {
    PlanStep s;
    s.kind = kind;
    s.stage = std::move(stage);
    s.id = std::move(id);
    s.outputs = std::move(outputs);
    s.inputs = std::move(inputs);
    s.implicit = std::move(implicit);
    s.argv = std::move(argv);
    s.description = std::move(description);
    plan.steps.push_back(std::move(s));
    return plan.steps.back();
  };

  // Per character: segment, then voxelize at the shot's resolution.
  struct Side {
    std::string name, file, rig, rest, parts;
    std::vector<std::string> files;
  };
  Side sides[2] = {{"source", shot.source, "", "", "", {}},
                   {"target", shot.target, "", "", "", {}}};
  for (Side& s : sides) {
    std::string dir = B + "/" + s.name;
    s.rig = dir + "/rig.json";
    s.rest = dir + "/rest.ply";
    s.parts = dir + "/parts.vdb";
    s.files = characterFiles(s.file);
    std::vector<std::string> sidecars(s.files.begin() + 1, s.files.end());
    sidecars.push_back(exe("segment"));
    add(StepKind::PerCharacter, "segment", "segment_" + s.name, {s.rig, s.rest, dir + "/parts.png"},
        {s.file}, sidecars, {exe("segment"), s.file, "-o", dir, "--quiet"}, "segment " + s.name);
    add(StepKind::PerCharacter, "voxelize", "voxelize_" + s.name, {s.parts}, {s.rig},
        {s.rest, exe("voxelize")},
        {exe("voxelize"), s.rig, "-o", s.parts, "--resolution",
         std::to_string(shot.voxelResolution), "--quiet"},
        "voxelize " + s.name);
  }
  const Side& S = sides[0];
  const Side& T = sides[1];

  // A compare shot runs charmix only when it is one of the compared methods.
  const ShotCompare& cmp = shot.compare;
  const bool withCharmix = !cmp.enabled || cmp.has("charmix");

  // Per pair: the correspondence (automatic or the user's file), then the unified rig.
  const std::string unified = B + "/unified.json";
  if (withCharmix) {
    std::string corr = shot.correspondence;
    if (corr.empty()) {
      corr = B + "/correspondence.json";
      PlanStep& c = add(StepKind::PerPair, "correspond", "correspond",
                        {corr, B + "/correspondence.png"}, {S.rig, T.rig}, {exe("correspond")},
                        {exe("correspond"), S.rig, T.rig, "-o", corr, "--image",
                         B + "/correspondence.png", "--force", "--quiet"},
                        "correspond");
      if (!shot.edits.empty()) {
        c.argv.insert(c.argv.end(), {"--edit", shot.edits});
        c.inputs.push_back(shot.edits);
      }
      if (!shot.repair) c.argv.push_back("--no-repair");
    }
    // The unified rig's topology is the same for every t; blend re-places it at each frame's t.
    add(StepKind::PerPair, "unify", "unify", {unified, B + "/unified_rig.glb"},
        {corr, S.rig, T.rig}, {exe("unify")},
        {exe("unify"), corr, "--source", S.rig, "--target", T.rig, "--t", "0.5", "-o", unified,
         "--export-rig", B + "/unified_rig.glb", "--quiet"},
        "unify");
  }

  // One render command, the same camera and settings for every method of a frame.
  auto renderWords = [&](const std::string& mesh, const std::string& exr, int f,
                         const std::string& t) {
    std::vector<std::string> w{exe("render"), mesh,
                               "-o",          exr,
                               "--width",     std::to_string(shot.width),
                               "--height",    std::to_string(shot.height),
                               "--spp",       std::to_string(shot.spp),
                               "--material",  shot.material,
                               "--frame",     std::to_string(f),
                               "--t",         t,
                               "--source",    fs::path(shot.source).stem().string(),
                               "--target",    fs::path(shot.target).stem().string(),
                               "--quiet"};
    std::vector<std::string> cam = cameraWords(shot.camera);
    w.insert(w.end(), cam.begin(), cam.end());
    return w;
  };

  // Per frame: pose, blend at the frame's t, render; in a compare shot also each baseline
  // at the same t and its render, then the frame's labelled grid of every method.
  std::vector<std::string> videoFrames;
  std::vector<std::vector<std::string>> methodFrames(cmp.methods.size());  // [method][frame]
  for (int f = shot.frameStart; f <= shot.frameEnd; ++f) {
    const std::string num = frameNumber(f);
    const std::string t = formatT(shot.t.at(f));
    std::vector<std::string> cells;  // this frame's EXR per compared method
    if (withCharmix) {
      const std::string pose = B + "/frames/pose." + num + ".json";
      const std::string vdb = B + "/frames/blend." + num + ".vdb";
      const std::string ply = B + "/frames/blend." + num + ".ply";
      const std::string exr = cmp.enabled ? shot.methodFramePath("charmix", f) : shot.framePath(f);

      // pose reads the clip from the original characters (or the rig file) through the rigs.
      std::vector<std::string> words{
          exe("pose"), unified,
          "--frame",   std::to_string(shot.poseFrame >= 0 ? shot.poseFrame : f),
          "--fps",     formatT(shot.fps),
          "-o",        pose,
          "--quiet"};
      if (!shot.clip.empty()) {
        words.insert(words.end(), {"--clip", shot.clip});
        if (!shot.loop) words.push_back("--no-loop");
        if (shot.rootMotion != "keep")
          words.insert(words.end(), {"--root-motion", shot.rootMotion});
      }
      std::vector<std::string> poseImplicit{S.rig, T.rig, exe("pose")};
      poseImplicit.insert(poseImplicit.end(), S.files.begin(), S.files.end());
      poseImplicit.insert(poseImplicit.end(), T.files.begin(), T.files.end());
      if (!shot.clipFile.empty()) poseImplicit.push_back(shot.clipFile);
      add(StepKind::PerFrame, "pose", "pose." + num, {pose}, {unified}, poseImplicit, words,
          "pose " + num)
          .frame = f;

      words = {exe("blend"),
               "--pose",
               pose,
               "--t",
               t,
               "--source-parts",
               S.parts,
               "--target-parts",
               T.parts,
               "--mode",
               shot.blendMode,
               "-o",
               vdb,
               "--mesh",
               ply,
               "--quiet"};
      if (shot.blendVoxelSize > 0)
        words.insert(words.end(), {"--voxel-size", formatT(shot.blendVoxelSize)});
      // The blend reads each character again for its skinned parts and base colours.
      std::vector<std::string> blendImplicit{unified, S.rig, T.rig, exe("blend")};
      blendImplicit.insert(blendImplicit.end(), S.files.begin(), S.files.end());
      blendImplicit.insert(blendImplicit.end(), T.files.begin(), T.files.end());
      add(StepKind::PerFrame, "blend", "blend." + num, {vdb, ply}, {pose, S.parts, T.parts},
          blendImplicit, words, "blend " + num + " t=" + t)
          .frame = f;

      words = renderWords(ply, exr, f, t);
      // The mattes name the unified bones the blend labels its mesh with.
      words.insert(words.end(), {"--bones", unified});
      std::vector<std::string> outputs{exr, exrRgbaPath(exr)};
      // The render composites each frame for the video as it renders it (in parallel, per
      // frame): beside the EXR with render.preview, else under build/. A compare shot's
      // video is made of its grids instead.
      if (!cmp.enabled || shot.preview) {
        const std::string png = cmp.enabled    ? exr.substr(0, exr.size() - 4) + ".png"
                                : shot.preview ? shot.framePath(f, ".png")
                                               : B + "/frames/video." + num + ".png";
        words.insert(words.end(), {"--preview", png});
        outputs.push_back(png);
        if (!cmp.enabled) videoFrames.push_back(png);
      }
      add(StepKind::PerFrame, "render", "render." + num, outputs, {ply}, {unified, exe("render")},
          words, "render " + num)
          .frame = f;
      if (!cmp.enabled) plan.frames.push_back(exr);
    }
    for (size_t m = 0; m < cmp.methods.size(); ++m) {
      const std::string& method = cmp.methods[m];
      const std::string exr = shot.methodFramePath(method, f);
      cells.push_back(exr);
      methodFrames[m].push_back(exr);
      if (method == "charmix") continue;  // rendered above
      // The baselines read the segment and voxelize outputs, as blend does: rest shapes.
      const std::string vdb = B + "/frames/" + method + "." + num + ".vdb";
      const std::string ply = B + "/frames/" + method + "." + num + ".ply";
      std::vector<std::string> words{
          exe("baseline"), "--method", method, "--source", S.rig,    "--target", T.rig,
          "--t",           t,          "-o",   vdb,        "--mesh", ply,        "--quiet"};
      if (cmp.resolution > 0)
        words.insert(words.end(), {"--resolution", std::to_string(cmp.resolution)});
      if (method == "conv-wasserstein") {
        if (cmp.sigma > 0) words.insert(words.end(), {"--sigma", formatT(cmp.sigma)});
        if (cmp.iterations > 0)
          words.insert(words.end(), {"--iterations", std::to_string(cmp.iterations)});
      }
      add(StepKind::PerFrame, "baseline", method + "." + num, {vdb, ply},
          {S.rig, S.parts, T.rig, T.parts}, {exe("baseline")}, words,
          method + " " + num + " t=" + t)
          .frame = f;
      words = renderWords(ply, exr, f, t);
      std::vector<std::string> outputs{exr, exrRgbaPath(exr)};
      if (shot.preview) {
        const std::string png = exr.substr(0, exr.size() - 4) + ".png";
        words.insert(words.end(), {"--preview", png});
        outputs.push_back(png);
      }
      add(StepKind::PerFrame, "render", "render." + method + "." + num, outputs, {ply},
          {exe("render")}, words, "render " + method + " " + num)
          .frame = f;
    }
    if (cmp.enabled) {
      // The frame's grid: every method's render with the same camera, row-major in the
      // shot's method order, each cell at the render's own size.
      const std::string grid = shot.framePath(f, ".png");
      std::vector<std::string> words{(scripts / "contact-sheet").string(), "--columns",
                                     std::to_string(cmp.columns()), "--width",
                                     std::to_string(shot.width)};
      for (size_t m = 0; m < cells.size(); ++m) {
        char label[96];
        std::snprintf(label, sizeof label, "%s  t=%.2f", cmp.methods[m].c_str(), shot.t.at(f));
        // A blank label, not none: contact-sheet names an unlabelled tile after its file.
        words.insert(words.end(),
                     {"-l", cmp.labels ? std::string(label) : std::string(" "), cells[m]});
      }
      words.insert(words.end(), {"-o", grid});
      add(StepKind::PerFrame, "grid", "grid." + num, {grid}, cells,
          {(scripts / "contact-sheet").string()}, words, "grid " + num)
          .frame = f;
      plan.frames.push_back(grid);
      videoFrames.push_back(grid);
    }
  }
  plan.frameStage = cmp.enabled ? "grid" : "render";

  // Assembly, beside the frames: the MP4 of every frame's composite (a compare shot: its
  // grid) at the shot's rate (only encoding is left: one serial oiiotool composite per frame
  // cost more than the frames' blends), and a contact sheet of up to 8 frames spread over
  // the shot, each labelled with its frame and t (a compare shot: a row per method).
  const std::string folder = fs::path(shot.output).parent_path().string();
  const std::string prefix = folder.empty() ? "" : folder + "/";
  plan.video = prefix + shot.name + ".mp4";
  plan.contactSheet = prefix + "contact_sheet.png";
  std::vector<std::string> words{(scripts / "png-to-mp4").string(), "--fps", formatT(shot.fps),
                                 plan.video};
  words.insert(words.end(), videoFrames.begin(), videoFrames.end());
  add(StepKind::Assembly, "video", "video", {plan.video}, videoFrames,
      {(scripts / "png-to-mp4").string()}, words, "video " + plan.video);

  const int n = int(plan.frames.size());
  const int shown = std::min(n, cmp.enabled ? 6 : 8);
  auto spread = [&](int i) {
    return shown > 1 ? int(std::lround(double(i) * (n - 1) / (shown - 1))) : 0;
  };
  std::vector<std::string> sheetFrames;
  if (cmp.enabled) {
    // A row per method, up to six frames spread over the shot as columns.
    words = {(scripts / "contact-sheet").string(), "--columns", std::to_string(shown), "--width",
             std::to_string(std::min(shot.width, 320))};
    for (size_t m = 0; m < cmp.methods.size(); ++m)
      for (int i = 0; i < shown; ++i) {
        int k = spread(i);
        char label[96];
        std::snprintf(label, sizeof label, "%s  t=%.2f", cmp.methods[m].c_str(),
                      shot.t.at(shot.frameStart + k));
        words.insert(words.end(), {"-l", cmp.labels ? std::string(label) : std::string(" "),
                                   methodFrames[m][size_t(k)]});
        sheetFrames.push_back(methodFrames[m][size_t(k)]);
      }
  } else {
    words = {(scripts / "contact-sheet").string(), "--columns", std::to_string(std::min(shown, 4))};
    for (int i = 0; i < shown; ++i) {
      int k = spread(i);
      int f = shot.frameStart + k;
      char label[64];
      std::snprintf(label, sizeof label, "frame %d  t=%.2f", f, shot.t.at(f));
      words.insert(words.end(), {"-l", label, plan.frames[size_t(k)]});
      sheetFrames.push_back(plan.frames[size_t(k)]);
    }
  }
  words.insert(words.end(), {"-o", plan.contactSheet});
  add(StepKind::Assembly, "contact-sheet", "contact_sheet", {plan.contactSheet}, sheetFrames,
      {(scripts / "contact-sheet").string()}, words, "contact sheet " + plan.contactSheet);

  // Every string of every step goes into build.ninja, the Makefile and the job scripts.
  // loadShot() refuses a shot's own strings naming their keys; what is left to catch here
  // comes from where charmix is installed (the executables' and scripts' folders).
  for (const PlanStep& s : plan.steps) {
    for (const auto* files : {&s.outputs, &s.inputs, &s.implicit})
      for (const std::string& f : *files)
        if (std::string why = unplannablePath(f); !why.empty())
          throw InputError(shot.file, s.id, "the file '" + visibleText(f) + "' " + why);
    for (const std::string& w : s.argv)
      if (std::string why = unplannableWord(w); !why.empty())
        throw InputError(shot.file, s.id, "the command word '" + visibleText(w) + "' " + why);
    if (std::string why = unplannableWord(s.description); !why.empty())
      throw InputError(shot.file, s.id, "the description " + why);
  }
  return plan;
}

}  // namespace charmix
