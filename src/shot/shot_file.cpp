#include "shot/shot_file.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <regex>
#include <set>

#include "core/clip_sampler.h"
#include "core/errors.h"
#include "core/frame_budget.h"
#include "io/file_bytes.h"
#include "io/gltf_reader.h"
#include "shot/plan_text.h"

namespace fs = std::filesystem;

namespace charmix {
namespace {

// Reads typed values out of the shot, naming the key path and line (or --set) in every
// error, and refusing keys the format does not know (pbrt's ReportUnused, but eager).
class Reader {
 public:
  Reader(std::string file, std::set<std::string> overridden)
      : file_(std::move(file)), overridden_(std::move(overridden)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& problem) const {
    throw InputError(visibleText(file_), visibleText(key) + at(n, key), visibleText(problem));
  }

  /// Where `key` (node `n`) was given: " (from --set)", " (line N)", or empty.
  std::string at(const YAML::Node& n, const std::string& key) const {
    for (const std::string& o : overridden_)  // an override, or a key inside one
      if (key == o || key.rfind(o + ".", 0) == 0 || key.rfind(o + "[", 0) == 0)
        return " (from --set)";
    if (n.IsDefined() && n.Mark().line >= 0)
      return " (line " + std::to_string(n.Mark().line + 1) + ")";
    return "";
  }

  static std::string show(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    return "nothing";
  }

  void requireMap(const YAML::Node& n, const std::string& key, const std::set<std::string>& allowed) const {
    if (!n.IsMap()) fail(n, key, "expected a map, got " + show(n));
    for (const auto& kv : n) {
      std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string list;
        for (const std::string& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, join(key, k), "unknown key (allowed: " + list + ")");
      }
    }
  }

  static std::string join(const std::string& a, const std::string& b) { return a.empty() ? b : a + "." + b; }

  std::string string(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a string, got " + show(n));
    return n.Scalar();
  }

  double number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
    if (!n.IsScalar()) fail(n, key, "expected a number, got " + show(n));
    const std::string& s = n.Scalar();
    size_t used = 0;
    double d = 0;
    try {
      d = std::stod(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != s.size() || !std::isfinite(d)) fail(n, key, "expected a number, got '" + s + "'");
    if (d < lo || d > hi) fail(n, key, s + " is outside [" + fmt(lo) + ", " + fmt(hi) + "]");
    return d;
  }

  int integer(const YAML::Node& n, const std::string& key, int lo, int hi) const {
    if (!n.IsScalar()) fail(n, key, "expected a whole number, got " + show(n));
    const std::string& s = n.Scalar();
    size_t used = 0;
    long d = 0;
    try {
      d = std::stol(s, &used);
    } catch (...) {
      used = 0;
    }
    if (used == 0 || used != s.size()) fail(n, key, "expected a whole number, got '" + s + "'");
    if (d < lo || d > hi) fail(n, key, s + " is outside [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return static_cast<int>(d);
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    std::string s = n.IsScalar() ? n.Scalar() : "";
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
    fail(n, key, "expected true or false, got " + show(n));
  }

  std::array<double, 3> vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected [x, y, z], got " + show(n));
    std::array<double, 3> v{};
    for (size_t i = 0; i < 3; ++i) v[i] = number(n[i], key + "[" + std::to_string(i) + "]", -1e9, 1e9);
    return v;
  }

  /// An input file relative to the shot's folder; must exist.
  std::string inputFile(const YAML::Node& n, const std::string& key) const {
    return existing(n, key, string(n, key));
  }

  std::string existing(const YAML::Node& n, const std::string& key, const std::string& given) const {
    fs::path p = given;
    if (p.is_relative()) p = fs::path(file_).parent_path() / p;
    p = fs::absolute(p).lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec)) fail(n, key, "no such file: " + given + " (looked for " + p.string() + ")");
    // The absolute path is an input of the plan's edges and a word of its commands.
    if (std::string why = unplannablePath(p.string()); !why.empty())
      fail(n, key, "the path " + p.string() + " " + why);
    return p.string();
  }

  static std::string fmt(double d) {
    char b[32];
    std::snprintf(b, sizeof b, "%g", d);
    return b;
  }

 private:
  std::string file_;
  std::set<std::string> overridden_;
};

// --set key.path=VALUE: VALUE parsed as YAML and placed into the document before validation.
std::string applyOverride(YAML::Node root, const std::string& file, const std::string& spec) {
  auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError(file, "--set " + spec, "expected KEY.PATH=VALUE");
  std::string path = spec.substr(0, eq), value = spec.substr(eq + 1);
  std::vector<std::string> parts;
  size_t start = 0;
  while (true) {
    size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const std::string& p : parts)
    if (p.empty()) throw InputError(file, "--set " + spec, "empty key in '" + path + "'");
  YAML::Node v;
  try {
    v = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw InputError(file, "--set " + path, "value is not YAML: " + e.msg);
  }
  YAML::Node cur = root;
  std::string walked;
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    walked = walked.empty() ? parts[i] : walked + "." + parts[i];
    YAML::Node next = cur[parts[i]];
    if (next.IsDefined() && !next.IsMap() && !next.IsNull())
      throw InputError(file, "--set " + path, walked + " is not a map in the shot (set it whole: --set '" + walked + "={...}')");
    if (!next.IsDefined() || next.IsNull()) {
      cur[parts[i]] = YAML::Node(YAML::NodeType::Map);
      next = cur[parts[i]];
    }
    cur.reset(next);  // rebind, not assign: assignment would overwrite the parent's value
  }
  cur[parts.back()] = v;
  return path;
}

void readT(const Reader& r, const YAML::Node& n, Shot* shot) {
  if (n.IsScalar()) {
    shot->t = TCurve::constant(r.number(n, "t", 0, 1));
    return;
  }
  r.requireMap(n, "t", {"keys"});
  YAML::Node keys = n["keys"];
  if (!keys) r.fail(n, "t.keys", "missing (t is a number or {keys: [[frame, t, interp], ...]})");
  if (!keys.IsSequence() || keys.size() == 0)
    r.fail(keys, "t.keys", "expected a list of [frame, t, interp], got " + Reader::show(keys));
  std::vector<TKey> out;
  for (size_t i = 0; i < keys.size(); ++i) {
    std::string key = "t.keys[" + std::to_string(i) + "]";
    YAML::Node k = keys[i];
    if (!k.IsSequence() || k.size() < 2 || k.size() > 3)
      r.fail(k, key, "expected [frame, t] or [frame, t, linear|smoothstep|hold], got " + Reader::show(k));
    TKey tk;
    tk.frame = r.integer(k[0], key + "[0]", -1000000, 1000000);
    tk.t = r.number(k[1], key + "[1]", 0, 1);
    if (k.size() == 3) {
      std::string name = r.string(k[2], key + "[2]");
      if (!parseTInterp(name, &tk.interp))
        r.fail(k[2], key + "[2]", "unknown interpolation '" + name + "' (linear, smoothstep or hold)");
    }
    if (!out.empty() && tk.frame <= out.back().frame)
      r.fail(k[0], key + "[0]", "frame " + std::to_string(tk.frame) + " does not follow the previous key's " +
                                    std::to_string(out.back().frame));
    // A key outside the frames would be cut without a word: the curve the user wrote is
    // not the one rendered.
    if (tk.frame < shot->frameStart || tk.frame > shot->frameEnd)
      r.fail(k[0], key + "[0]",
             "frame " + std::to_string(tk.frame) + " is " +
                 (tk.frame < shot->frameStart
                      ? "before frames.start " + std::to_string(shot->frameStart)
                      : "past frames.end " + std::to_string(shot->frameEnd)) +
                 " (keys lie within the shot's frames " + std::to_string(shot->frameStart) + "-" +
                 std::to_string(shot->frameEnd) + ")");
    out.push_back(tk);
  }
  shot->t = TCurve::keyed(std::move(out));
}

void readAnimation(const Reader& r, const YAML::Node& n, Shot* shot) {
  r.requireMap(n, "animation", {"clip", "loop", "fps", "root_motion", "hold_frame"});
  if (n["clip"]) {
    YAML::Node c = n["clip"];
    std::string spec = r.string(c, "animation.clip");
    auto colon = spec.find(':');
    std::string side = spec.substr(0, colon);
    if (colon == std::string::npos || colon + 1 == spec.size() || (side != "source" && side != "target" && side != "rig"))
      r.fail(c, "animation.clip", "expected source:NAME, source:#N, target:NAME, target:#N or rig:FILE.glb[:NAME], got '" + spec + "'");
    if (side == "rig") {
      // rig:FILE.glb[:NAME]: the file ends at its extension, the clip name may follow.
      std::string rest = spec.substr(colon + 1), file = rest, clip;
      for (const char* ext : {".glb:", ".gltf:"}) {
        auto at = rest.find(ext);
        if (at != std::string::npos) {
          file = rest.substr(0, at + std::string(ext).size() - 1);
          clip = rest.substr(at + std::string(ext).size());
          break;
        }
      }
      auto endsWith = [](const std::string& s, const std::string& e) {
        return s.size() >= e.size() && s.compare(s.size() - e.size(), e.size(), e) == 0;
      };
      if (!endsWith(file, ".glb") && !endsWith(file, ".gltf"))
        r.fail(c, "animation.clip", "rig: needs a .glb or .gltf file, got '" + file + "'");
      shot->clipFile = r.existing(c, "animation.clip", file);
      shot->clip = "rig:" + shot->clipFile + (clip.empty() ? "" : ":" + clip);
    } else {
      shot->clip = spec;
    }
    if (std::string why = unplannableWord(shot->clip); !why.empty()) r.fail(c, "animation.clip", "'" + spec + "' " + why);
    shot->keyAt["animation.clip"] = r.at(c, "animation.clip");
  }
  if (n["loop"]) shot->loop = r.boolean(n["loop"], "animation.loop");
  if (n["fps"]) shot->fps = r.number(n["fps"], "animation.fps", 1, 1000);
  if (n["hold_frame"]) {
    shot->poseFrame = r.integer(n["hold_frame"], "animation.hold_frame", 0, 1000000);
    shot->keyAt["animation.hold_frame"] = r.at(n["hold_frame"], "animation.hold_frame");
  }
  if (n["root_motion"]) {
    shot->rootMotion = r.string(n["root_motion"], "animation.root_motion");
    if (shot->rootMotion != "keep" && shot->rootMotion != "remove")
      r.fail(n["root_motion"], "animation.root_motion", "expected keep or remove, got '" + shot->rootMotion + "'");
  }
}

void readCamera(const Reader& r, const YAML::Node& n, Shot* shot) {
  ShotCamera& cam = shot->camera;
  if (n.IsScalar()) {
    if (n.Scalar() != "auto") r.fail(n, "camera", "expected auto or a map (turntable, or position/look_at/fov), got '" + n.Scalar() + "'");
    return;
  }
  r.requireMap(n, "camera", {"turntable", "azimuth", "elevation", "position", "look_at", "fov"});
  bool fixed = n["position"] || n["look_at"] || n["fov"];
  if (fixed && (n["turntable"] || n["azimuth"] || n["elevation"]))
    r.fail(n, "camera", "position/look_at/fov (a fixed camera) cannot be combined with turntable/azimuth/elevation");
  if (fixed) {
    if (!n["position"] || !n["look_at"]) r.fail(n, "camera", "a fixed camera needs both position and look_at");
    cam.kind = ShotCamera::Fixed;
    cam.position = r.vec3(n["position"], "camera.position");
    cam.lookAt = r.vec3(n["look_at"], "camera.look_at");
    if (n["fov"]) cam.fov = r.number(n["fov"], "camera.fov", 1, 170);
    return;
  }
  if (n["turntable"]) {
    cam.kind = ShotCamera::Turntable;
    cam.turntableFrames = r.integer(n["turntable"], "camera.turntable", 1, 100000);
  }
  if (n["azimuth"]) cam.azimuth = r.number(n["azimuth"], "camera.azimuth", -360, 360);
  if (n["elevation"]) cam.elevation = r.number(n["elevation"], "camera.elevation", -89, 89);
}

// The methods a compare shot knows: charmix itself, then charmix-baseline's.
const char* const kCompareMethods[] = {"charmix", "sdf-lerp", "levelset-morph", "conv-wasserstein"};

void readCompare(const Reader& r, const YAML::Node& n, Shot* shot) {
  ShotCompare& c = shot->compare;
  r.requireMap(n, "compare", {"methods", "layout", "labels", "resolution", "sigma", "iterations"});
  c.enabled = true;
  std::string known;
  for (const char* m : kCompareMethods) known += (known.empty() ? "" : ", ") + std::string(m);
  YAML::Node ms = n["methods"];
  if (!ms) r.fail(n, "compare.methods", "missing (a list of two or more of " + known + ")");
  if (!ms.IsSequence() || ms.size() < 2)
    r.fail(ms, "compare.methods", "expected a list of two or more of " + known + ", got " + Reader::show(ms));
  for (size_t i = 0; i < ms.size(); ++i) {
    const std::string key = "compare.methods[" + std::to_string(i) + "]";
    std::string m = r.string(ms[i], key);
    if (std::find(std::begin(kCompareMethods), std::end(kCompareMethods), m) == std::end(kCompareMethods))
      r.fail(ms[i], key, "unknown method '" + m + "' (" + known + ")");
    if (c.has(m)) r.fail(ms[i], key, "'" + m + "' is listed twice");
    c.methods.push_back(m);
  }
  if (n["layout"]) {
    std::string l = r.string(n["layout"], "compare.layout");
    if (l != "grid" && l != "row") r.fail(n["layout"], "compare.layout", "expected grid or row, got '" + l + "'");
    c.row = l == "row";
  }
  if (n["labels"]) c.labels = r.boolean(n["labels"], "compare.labels");
  if (n["resolution"]) c.resolution = r.integer(n["resolution"], "compare.resolution", 16, 512);
  if (n["sigma"]) c.sigma = r.number(n["sigma"], "compare.sigma", 0.25, 1000);
  if (n["iterations"]) c.iterations = r.integer(n["iterations"], "compare.iterations", 1, 100000);
}

}  // namespace

int ShotCompare::columns() const {
  const int n = static_cast<int>(methods.size());
  if (row) return n;
  int c = static_cast<int>(std::ceil(std::sqrt(double(n))));
  return c < 1 ? 1 : c;
}

bool ShotCompare::has(const std::string& method) const {
  return std::find(methods.begin(), methods.end(), method) != methods.end();
}

std::string Shot::methodFramePath(const std::string& method, int frame) const {
  fs::path p = framePath(frame);
  return (p.parent_path() / method / p.filename()).string();
}

std::string Shot::framePath(int frame, const std::string& extension) const {
  auto a = output.find('#');
  auto b = output.find_first_not_of('#', a);
  std::string digits = std::to_string(frame);
  size_t width = (b == std::string::npos ? output.size() : b) - a;
  if (digits.size() < width) digits = std::string(width - digits.size(), '0') + digits;
  std::string p = output.substr(0, a) + digits + (b == std::string::npos ? "" : output.substr(b));
  if (extension != ".exr" && p.size() >= 4 && p.compare(p.size() - 4, 4, ".exr") == 0)
    p = p.substr(0, p.size() - 4) + extension;
  return p;
}

std::string outsideOutputRoots(const std::string& output, const std::string& outputRoot) {
  const fs::path norm = fs::path(output).lexically_normal();
  if (norm.is_relative() && norm.begin() != norm.end()) {
    const std::string first = norm.begin()->string();
    if ((first == "renders" || first == "build") && std::next(norm.begin()) != norm.end())
      return "";
  }
  std::string roots = "the project's renders/ and build/ folders";
  if (!outputRoot.empty()) {
    std::error_code ec;
    const fs::path root = fs::absolute(outputRoot, ec).lexically_normal();
    const fs::path abs = fs::absolute(norm, ec).lexically_normal();
    const fs::path rel = abs.lexically_relative(root);
    if (!rel.empty() && *rel.begin() != ".." && rel != ".") return "";
    roots += " and --output-root " + root.string();
  }
  return "'" + output + "' is outside " + roots +
         (outputRoot.empty() ? " (pass --output-root DIR to write under DIR)" : "");
}

Shot loadShot(const std::string& path, const std::vector<std::string>& overrides,
              const std::string& outputRoot) {
  YAML::Node root;
  // Through the capped reader: a FIFO or a device named as the shot is refused, not read.
  const std::vector<unsigned char> bytes = readFileBytes(path);
  try {
    root = YAML::Load(std::string(bytes.begin(), bytes.end()));
  } catch (const YAML::ParserException& e) {
    throw InputError(visibleText(path), "line " + std::to_string(e.mark.line + 1),
                     "YAML syntax error: " + e.msg);
  }
  if (!root.IsMap()) throw InputError(path, "", "a shot is a YAML map starting with 'version: 1'");
  std::set<std::string> overridden;
  for (const std::string& o : overrides) overridden.insert(applyOverride(root, path, o));

  Reader r(path, overridden);
  Shot shot;
  shot.file = path;
  r.requireMap(
      root, "",
      {"version", "name", "source", "target", "correspondence", "edits", "repair", "animation",
       "frames", "t", "voxel", "blend", "camera", "render", "output", "compare"});
  // version first: a future format's other keys would only confuse the messages.
  if (!root["version"]) r.fail(root, "version", "missing: a shot starts with 'version: 1'");
  if (!root["version"].IsScalar() || root["version"].Scalar() != "1")
    r.fail(root["version"], "version", "unsupported shot version " + Reader::show(root["version"]) + " (this charmix reads version 1)");

  for (const char* required : {"name", "source", "target", "frames"})
    if (!root[required]) r.fail(root, required, "missing (required)");
  shot.name = r.string(root["name"], "name");
  if (!std::regex_match(shot.name, std::regex("[A-Za-z0-9_][A-Za-z0-9_.-]*")))
    r.fail(root["name"], "name", "'" + shot.name + "' must be letters, digits, '_', '-' or '.' (it names folders)");
  shot.source = r.inputFile(root["source"], "source");
  shot.target = r.inputFile(root["target"], "target");
  if (root["correspondence"]) {
    std::string c = r.string(root["correspondence"], "correspondence");
    if (c != "auto") shot.correspondence = r.inputFile(root["correspondence"], "correspondence");
  }
  // Keys that steer charmix-correspond: refused beside a correspondence file of the user's.
  auto automaticOnly = [&](const char* key, const std::string& what) {
    if (!shot.correspondence.empty())
      r.fail(root[key], key,
             what + " apply to an automatic correspondence; edit the correspondence file instead");
  };
  if (root["edits"]) {
    automaticOnly("edits", "edits");
    shot.edits = r.inputFile(root["edits"], "edits");
  }
  if (root["repair"]) {
    automaticOnly("repair", "repairs");
    shot.repair = r.boolean(root["repair"], "repair");
  }
  if (root["animation"]) readAnimation(r, root["animation"], &shot);

  YAML::Node fr = root["frames"];
  r.requireMap(fr, "frames", {"start", "end"});
  if (!fr["end"]) r.fail(fr, "frames.end", "missing (required)");
  if (fr["start"]) shot.frameStart = r.integer(fr["start"], "frames.start", 0, 1000000);
  shot.frameEnd = r.integer(fr["end"], "frames.end", 0, 1000000);
  shot.keyAt["frames.end"] = r.at(fr["end"], "frames.end");
  if (shot.frameEnd < shot.frameStart)
    r.fail(fr["end"], "frames.end", std::to_string(shot.frameEnd) + " is before frames.start " + std::to_string(shot.frameStart));
  if (shot.frameEnd - shot.frameStart + 1 > kMaxShotFrames)
    r.fail(fr["end"], "frames.end",
           std::to_string(shot.frameEnd - shot.frameStart + 1) + " frames are more than the " +
               std::to_string(kMaxShotFrames) + " a shot may plan (split it into shots)");

  if (root["t"]) readT(r, root["t"], &shot);
  else shot.t = TCurve::constant(0.5);

  if (root["voxel"]) {
    r.requireMap(root["voxel"], "voxel", {"resolution"});
    if (root["voxel"]["resolution"]) shot.voxelResolution = r.integer(root["voxel"]["resolution"], "voxel.resolution", 32, 512);
  }
  if (root["blend"]) {
    YAML::Node b = root["blend"];
    r.requireMap(b, "blend", {"mode", "voxel_size"});
    if (b["mode"]) {
      shot.blendMode = r.string(b["mode"], "blend.mode");
      if (shot.blendMode != "rigid" && shot.blendMode != "advect" && shot.blendMode != "revoxelize")
        r.fail(b["mode"], "blend.mode", "'" + shot.blendMode + "' is not a blend mode (advect, revoxelize, rigid)");
    }
    if (b["voxel_size"]) shot.blendVoxelSize = r.number(b["voxel_size"], "blend.voxel_size", 1e-6, 1e6);
  }
  if (root["camera"]) readCamera(r, root["camera"], &shot);
  if (root["render"]) {
    YAML::Node n = root["render"];
    r.requireMap(n, "render", {"width", "height", "spp", "material", "preview"});
    if (n["width"]) shot.width = r.integer(n["width"], "render.width", 1, 16384);
    if (n["height"]) shot.height = r.integer(n["height"], "render.height", 1, 16384);
    if (n["spp"]) shot.spp = r.integer(n["spp"], "render.spp", 1, 4096);
    if (n["material"]) {
      shot.material = r.string(n["material"], "render.material");
      if (shot.material != "clay" && shot.material != "parts" && shot.material != "albedo")
        r.fail(n["material"], "render.material",
               "expected clay, parts or albedo, got '" + shot.material + "'");
    }
    if (n["preview"]) shot.preview = r.boolean(n["preview"], "render.preview");
    if (std::string why = framePixelsOverBudget(shot.width, shot.height); !why.empty())
      r.fail(n, "render.width", why);
    if (std::string why = frameSamplesOverBudget(shot.width, shot.height, shot.spp); !why.empty())
      r.fail(n, "render.spp", why);
  }
  if (root["compare"]) {
    readCompare(r, root["compare"], &shot);
    // The baselines are rig-oblivious: they morph the rest shapes. A posed charmix column
    // beside them would compare poses, not interpolations.
    if (!shot.clip.empty())
      r.fail(root["animation"]["clip"], "animation.clip",
             "a compare shot is a rest-pose shot (the baselines morph rest shapes); remove the clip");
    if (shot.camera.kind != ShotCamera::Fixed) {
      // Auto and turntable cameras frame each render's own mesh: every cell of the grid
      // would be scaled to fill it, hiding the size differences a comparison is for.
      const bool given = root["camera"].IsDefined();
      r.fail(given ? root["camera"] : root["compare"], given ? "camera" : "compare",
             std::string("a compare shot needs a fixed camera (camera: {position: [x, y, z], "
                         "look_at: [x, y, z]}); ") +
                 (given ? "an automatic or turntable camera" : "the default automatic camera") +
                 " frames each method's mesh on its own");
    }
  }
  shot.output = "renders/" + shot.name + "/beauty.####.exr";
  if (root["output"]) {
    shot.output = r.string(root["output"], "output");
    auto a = shot.output.find('#');
    auto b = a == std::string::npos ? a : shot.output.find_first_not_of('#', a);
    if (a == std::string::npos || (b != std::string::npos && shot.output.find('#', b) != std::string::npos))
      r.fail(root["output"], "output", "needs one run of '#' for the frame number, like renders/shot/beauty.####.exr");
    if (shot.output.size() < 4 || shot.output.compare(shot.output.size() - 4, 4, ".exr") != 0)
      r.fail(root["output"], "output", "must end in .exr");
    if (shot.output.find('$') != std::string::npos) r.fail(root["output"], "output", "may not contain '$'");
    if (std::string why = unplannablePath(shot.output); !why.empty())
      r.fail(root["output"], "output", "'" + shot.output + "' " + why);
    if (std::string why = outsideOutputRoots(shot.output, outputRoot); !why.empty())
      r.fail(root["output"], "output", why);
  }
  return shot;
}

void checkShotClips(const Shot& shot) {
  if (shot.clip.empty()) return;
  auto where = [&](const std::string& key) {
    auto it = shot.keyAt.find(key);
    return key + (it == shot.keyAt.end() ? "" : it->second);
  };
  auto fail = [&](const std::string& key, const std::string& problem) {
    throw InputError(visibleText(shot.file), visibleText(where(key)), visibleText(problem));
  };
  // The spec as the pose stage splits it: source:|target: then NAME or #N; rig:FILE then
  // an optional :NAME|:#N, the first clip (#0) without one.
  const auto colon = shot.clip.find(':');
  const std::string side = shot.clip.substr(0, colon), rest = shot.clip.substr(colon + 1);
  std::string file, name, what;
  if (side == "rig") {
    file = shot.clipFile;
    name = rest.size() > file.size() + 1 ? rest.substr(file.size() + 1) : "#0";
    what = "the rig file " + fs::path(file).filename().string();
  } else {
    file = side == "source" ? shot.source : shot.target;
    name = rest;
    what = "the " + side + " " + fs::path(file).filename().string();
  }
  std::string ext = fs::path(file).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), ::tolower);
  // RigNet characters carry a skeleton and skin but never an animation.
  std::vector<Clip> clips;
  if (ext == ".glb" || ext == ".gltf") clips = readGltfCharacter(file).clips;
  if (clips.empty())
    fail(
        "animation.clip",
        "'" + shot.clip + "': " + what + " has no clips" +
            (side == "rig" ? "" : " (pose it with a clip of the other character, or a rig: file)"));
  Character holder;
  holder.clips = clips;
  const Clip* clip = nullptr;
  try {
    clip = &findCharacterClip(holder, name, file);
  } catch (const InputError&) {
    std::string names;
    for (const Clip& c : clips)
      names +=
          (names.empty() ? "" : ", ") + (c.name.empty() ? "#" + std::to_string(c.index) : c.name);
    fail("animation.clip",
         "'" + shot.clip + "': " + what + " has no clip '" + name + "' (has: " + names + ")");
  }
  if (!shot.loop) {
    // Without loop the pose stage refuses a frame past the clip's end: the last frame the
    // shot poses is frames.end, or the held frame.
    const bool held = shot.poseFrame >= 0;
    const int last = held ? shot.poseFrame : shot.frameEnd;
    try {
      characterClipTime(*clip, last, shot.fps, false, file);
    } catch (const InputError&) {
      fail(held ? "animation.hold_frame" : "frames.end",
           "frame " + std::to_string(last) + " at " + Reader::fmt(shot.fps) + " fps is " +
               Reader::fmt(last / shot.fps) + " s, past the end of " + what + "'s clip '" + name +
               "' (" + Reader::fmt(clip->duration) + " s), and animation.loop is false");
    }
  }
}

}  // namespace charmix
