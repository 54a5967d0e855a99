#include "render/scene_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "core/errors.h"
#include "io/file_bytes.h"

namespace charmix {
namespace {

// Reads typed values out of one YAML file, naming the key path and line in every error.
class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& n, const std::string& key, const std::string& what) const {
    std::string where = n.Mark().line >= 0 ? " (line " + std::to_string(n.Mark().line + 1) + ")" : "";
    throw InputError(file_, key, what + where);
  }

  void onlyKeys(const YAML::Node& map, const std::string& key, std::set<std::string> allowed) const {
    if (!map.IsMap()) fail(map, key, "expected a mapping");
    for (const auto& kv : map) {
      std::string name = kv.first.as<std::string>();
      if (!allowed.count(name)) fail(kv.first, key.empty() ? name : key + "." + name, "unknown key");
    }
  }

  double number(const YAML::Node& n, const std::string& key, double lo, double hi) const {
    double v;
    try {
      v = n.as<double>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected a number");
    }
    if (!std::isfinite(v) || v < lo || v > hi)
      fail(n, key, "must be in [" + trim(lo) + ", " + trim(hi) + "]");
    return v;
  }

  int integer(const YAML::Node& n, const std::string& key, int lo, int hi) const {
    double v = number(n, key, lo, hi);
    if (v != std::floor(v)) fail(n, key, "expected a whole number");
    return int(v);
  }

  Vec3 vec3(const YAML::Node& n, const std::string& key) const {
    if (!n.IsSequence() || n.size() != 3) fail(n, key, "expected [x, y, z]");
    return {number(n[0], key + "[0]", -1e30, 1e30), number(n[1], key + "[1]", -1e30, 1e30),
            number(n[2], key + "[2]", -1e30, 1e30)};
  }

  std::string text(const YAML::Node& n, const std::string& key) const {
    if (!n.IsScalar()) fail(n, key, "expected a string");
    return n.as<std::string>();
  }

  bool boolean(const YAML::Node& n, const std::string& key) const {
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      fail(n, key, "expected true or false");
    }
  }

  std::string path(const YAML::Node& n, const std::string& key) const {
    std::filesystem::path p(text(n, key));
    if (p.is_relative()) p = std::filesystem::path(file_).parent_path() / p;
    return p.string();
  }

 private:
  static std::string trim(double v) {
    std::string s = std::to_string(v);
    while (s.size() > 1 && s.back() == '0') s.pop_back();
    if (s.back() == '.') s.pop_back();
    return s;
  }
  std::string file_;
};

}  // namespace

void applySceneConfig(const std::string& file, RenderSettings& s) {
  YAML::Node root;
  // Through the capped reader: a FIFO or a device is refused, not read.
  const std::vector<unsigned char> bytes = readFileBytes(file);
  try {
    root = YAML::Load(std::string(bytes.begin(), bytes.end()));
  } catch (const YAML::ParserException& e) {
    throw InputError(file, "", "YAML syntax error at line " + std::to_string(e.mark.line + 1) +
                                   ": " + e.msg);
  }
  Reader r(file);
  if (!root.IsMap()) throw InputError(file, "", "expected a mapping of settings");
  r.onlyKeys(root, "", {"version", "image", "material", "camera", "sun", "sky", "ground", "frame",
                        "t", "source", "target"});
  if (!root["version"]) throw InputError(file, "version", "missing (write version: 1)");
  if (r.integer(root["version"], "version", 0, 1000) != 1)
    r.fail(root["version"], "version", "only version 1 is understood");

  if (const YAML::Node img = root["image"]) {
    r.onlyKeys(img, "image", {"width", "height", "spp", "seed", "threads"});
    if (img["width"]) s.options.width = r.integer(img["width"], "image.width", 1, 16384);
    if (img["height"]) s.options.height = r.integer(img["height"], "image.height", 1, 16384);
    if (img["spp"]) s.options.samplesPerPixel = r.integer(img["spp"], "image.spp", 1, 4096);
    if (img["seed"]) s.options.seed = uint32_t(r.number(img["seed"], "image.seed", 0, 4294967295.0));
    if (img["threads"]) s.options.threads = r.integer(img["threads"], "image.threads", 0, 1024);
  }
  if (const YAML::Node m = root["material"]) {
    std::string v = r.text(m, "material");
    if (!parseMaterial(v, &s.options.material))
      r.fail(m, "material", "expected clay, parts or albedo, not '" + v + "'");
  }
  if (const YAML::Node c = root["camera"]) {
    r.onlyKeys(c, "camera", {"mode", "position", "look_at", "up", "fov", "azimuth", "elevation",
                             "margin", "frames"});
    CameraSpec& cam = s.camera;
    if (c["mode"]) {
      std::string v = r.text(c["mode"], "camera.mode");
      if (v == "auto") cam.mode = CameraSpec::Mode::Auto;
      else if (v == "pinhole") cam.mode = CameraSpec::Mode::Pinhole;
      else if (v == "turntable") cam.mode = CameraSpec::Mode::Turntable;
      else r.fail(c["mode"], "camera.mode", "expected auto, pinhole or turntable, not '" + v + "'");
    } else if (c["position"]) {
      cam.mode = CameraSpec::Mode::Pinhole;
    }
    if (cam.mode == CameraSpec::Mode::Pinhole && !(c["position"] && c["look_at"]))
      r.fail(c, "camera", "a pinhole camera needs position and look_at");
    if (c["position"]) cam.position = r.vec3(c["position"], "camera.position");
    if (c["look_at"]) cam.lookAt = r.vec3(c["look_at"], "camera.look_at");
    if (c["up"]) cam.up = r.vec3(c["up"], "camera.up");
    if (c["fov"]) cam.fov = r.number(c["fov"], "camera.fov", 1, 170);
    if (c["azimuth"]) cam.azimuth = r.number(c["azimuth"], "camera.azimuth", -3600, 3600);
    if (c["elevation"]) cam.elevation = r.number(c["elevation"], "camera.elevation", -89, 89);
    if (c["margin"]) cam.margin = r.number(c["margin"], "camera.margin", 1, 10);
    if (c["frames"]) cam.frames = r.integer(c["frames"], "camera.frames", 1, 100000);
  }
  Lighting& l = s.lighting;
  if (const YAML::Node n = root["sun"]) {
    r.onlyKeys(n, "sun", {"direction", "angle", "intensity", "color"});
    if (n["direction"]) {
      l.sunDirection = normalize(r.vec3(n["direction"], "sun.direction"));
      if (length(l.sunDirection) == 0) r.fail(n["direction"], "sun.direction", "must not be zero");
    }
    if (n["angle"]) l.sunAngle = r.number(n["angle"], "sun.angle", 0, 90);
    if (n["intensity"]) l.sunIntensity = r.number(n["intensity"], "sun.intensity", 0, 1e6);
    if (n["color"]) l.sunColor = r.vec3(n["color"], "sun.color");
  }
  if (const YAML::Node n = root["sky"]) {
    r.onlyKeys(n, "sky", {"intensity", "zenith", "horizon", "environment", "rotation"});
    if (n["intensity"]) l.skyIntensity = r.number(n["intensity"], "sky.intensity", 0, 1e6);
    if (n["zenith"]) l.skyZenith = r.vec3(n["zenith"], "sky.zenith");
    if (n["horizon"]) l.skyHorizon = r.vec3(n["horizon"], "sky.horizon");
    if (n["environment"]) l.environment = r.path(n["environment"], "sky.environment");
    if (n["rotation"]) l.environmentRotation = r.number(n["rotation"], "sky.rotation", -3600, 3600);
  }
  if (const YAML::Node n = root["ground"]) {
    r.onlyKeys(n, "ground", {"enabled", "albedo"});
    if (n["enabled"]) l.ground = r.boolean(n["enabled"], "ground.enabled");
    if (n["albedo"]) l.groundAlbedo = r.number(n["albedo"], "ground.albedo", 0, 1);
  }
  if (root["frame"]) s.frame = r.integer(root["frame"], "frame", -1000000, 1000000);
  if (root["t"]) s.t = r.number(root["t"], "t", -1e6, 1e6);
  if (root["source"]) s.source = r.text(root["source"], "source");
  if (root["target"]) s.target = r.text(root["target"], "target");
}

}  // namespace charmix
