#include "render/render_stage.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "core/errors.h"
#include "core/frame_budget.h"
#include "core/version.h"
#include "io/exr_file.h"
#include "io/file_bytes.h"
#include "io/image_file.h"
#include "render/camera.h"
#include "render/part_names.h"
#include "render/render_mesh.h"
#include "render/renderer.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;

std::string lowerExtension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return e;
}

// Fails before hours of rendering, not after: the folder must exist and take new files.
void checkWritableFolder(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw IoError(path, "output folder does not exist");
  if (::access(dir.c_str(), W_OK | X_OK) != 0) throw IoError(path, "output folder is not writable");
  if (fs::is_directory(path, ec)) throw IoError(path, "is a folder");
}

Camera placeCamera(const CameraSpec& spec, const RenderMesh& mesh, const RenderSettings& s) {
  const Bounds b = meshBounds(mesh);
  const int w = s.options.width, h = s.options.height;
  switch (spec.mode) {
    case CameraSpec::Mode::Pinhole: {
      Camera c;
      c.position = spec.position;
      c.lookAt = spec.lookAt;
      c.up = spec.up;
      c.fovY = spec.fov;
      return c;
    }
    case CameraSpec::Mode::Turntable:
      return turntableCamera(b, w, h, spec.fov, s.frame, spec.frames, spec.azimuth,
                             spec.elevation, spec.margin);
    case CameraSpec::Mode::Auto:
    default:
      return frameMesh(mesh, w, h, spec.fov, spec.azimuth, spec.elevation, spec.margin);
  }
}

uint8_t toSrgb8(double linear) {
  double x = std::clamp(linear, 0.0, 1.0);
  double s = x <= 0.0031308 ? x * 12.92 : 1.055 * std::pow(x, 1 / 2.4) - 0.055;
  return static_cast<uint8_t>(std::lround(s * 255));
}

// The frame over a light studio backdrop darkened by the ground shadow, as the video and
// contact-sheet scripts composite it.
Rgb8Image composite(const ExrFrame& img) {
  const Vec3 backdrop{0.72, 0.72, 0.74};
  Rgb8Image out;
  out.width = img.width;
  out.height = img.height;
  out.pixels.resize(size_t(img.width) * img.height * 3);
  for (size_t i = 0; i < size_t(img.width) * img.height; ++i) {
    const float* p = &img.rgba[i * 4];
    double under = (1 - p[3]) * (1 - img.shadow[i]);
    for (int c = 0; c < 3; ++c) out.pixels[i * 3 + c] = toSrgb8(p[c] + under * backdrop[c]);
  }
  return out;
}

}  // namespace

std::string expandFramePattern(const std::string& pattern, int frame) {
  size_t end = pattern.find_last_of('#');
  if (end == std::string::npos) return pattern;
  size_t begin = end;
  while (begin > 0 && pattern[begin - 1] == '#') --begin;
  std::string digits = std::to_string(std::abs(frame));
  size_t width = end - begin + 1;
  if (digits.size() < width) digits.insert(0, width - digits.size(), '0');
  if (frame < 0) digits.insert(0, "-");
  return pattern.substr(0, begin) + digits + pattern.substr(end + 1);
}

void validateSettings(const RenderSettings& s) {
  if (s.input.empty()) throw ConfigError("an INPUT (.vdb or .ply) is required");
  if (s.output.empty()) throw ConfigError("-o FRAME.exr is required");
  if (lowerExtension(s.output) != ".exr")
    throw ConfigError(s.output + ": output must end in .exr");
  if (!s.report.empty() && lowerExtension(s.report) != ".json")
    throw ConfigError(s.report + ": --report must end in .json");
  if (!s.preview.empty() && lowerExtension(s.preview) != ".png")
    throw ConfigError(s.preview + ": --preview must end in .png");
  const RenderOptions& o = s.options;
  if (o.width < 1 || o.height < 1)
    throw ConfigError("image size " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                      ": width and height must be at least 1");
  if (o.width > 16384 || o.height > 16384) throw ConfigError("image size: at most 16384 per side");
  if (o.samplesPerPixel < 1 || o.samplesPerPixel > 4096)
    throw ConfigError("spp " + std::to_string(o.samplesPerPixel) + ": must be in [1, 4096]");
  if (std::string why = framePixelsOverBudget(o.width, o.height); !why.empty())
    throw ConfigError("--width x --height: " + why);
  if (std::string why = frameSamplesOverBudget(o.width, o.height, o.samplesPerPixel); !why.empty())
    throw ConfigError("--spp: " + why);
  const CameraSpec& c = s.camera;
  if (!(c.fov > 0 && c.fov < 180)) throw ConfigError("camera fov: must be in (0, 180) degrees");
  if (c.mode == CameraSpec::Mode::Pinhole && !(length(c.lookAt - c.position) > 0))
    throw ConfigError("camera: position and look_at must differ");
  if (!isFinite(c.position) || !isFinite(c.lookAt)) throw ConfigError("camera: not finite");
  if (c.frames < 1) throw ConfigError("camera frames: must be at least 1");
  if (!(length(s.lighting.sunDirection) > 0)) throw ConfigError("sun direction: must not be zero");
}

RenderResult runRender(const RenderSettings& s) {
  validateSettings(s);
  RenderResult result;
  result.outputPath = expandFramePattern(s.output, s.frame);
  checkWritableFolder(result.outputPath);
  if (!s.preview.empty()) {
    result.previewPath = expandFramePattern(s.preview, s.frame);
    checkWritableFolder(result.previewPath);
  }
  if (!s.report.empty()) checkWritableFolder(s.report);
  // Before the work, not after: a file charmix did not write is never replaced unasked.
  checkReplaceable(result.outputPath, "", s.force);
  checkReplaceable(exrRgbaPath(result.outputPath), "", s.force);
  if (!result.previewPath.empty()) checkReplaceable(result.previewPath, "", s.force);
  if (!s.report.empty()) checkReplaceable(s.report, "charmix.render-report/1", s.force);

  std::vector<std::string> partNames;
  if (!s.bones.empty()) partNames = readPartNames(s.bones);
  RenderMesh mesh = loadRenderMesh(s.input);
  if (s.options.material == Material::Albedo && mesh.colors.empty())
    result.warning = s.input + ": no vertex colours (red, green, blue) for material albedo; rendered as clay";
  for (int label : mesh.labels)
    if (!partNames.empty() && label >= int(partNames.size()))
      throw InputError(s.bones, "bones", "names " + std::to_string(partNames.size()) + " bones but " + s.input +
                                             " has part label " + std::to_string(label));
  result.triangles = static_cast<int>(mesh.triangles.size());
  Camera camera = placeCamera(s.camera, mesh, s);

  auto start = std::chrono::steady_clock::now();
  RenderedImage img = renderImage(mesh, camera, s.lighting, s.options);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.rays = img.rays;

  ExrFrame f;
  f.width = img.width;
  f.height = img.height;
  f.rgba = std::move(img.rgba);
  f.depth = std::move(img.depth);
  f.normal = std::move(img.normal);
  f.partId = std::move(img.partId);
  f.shadow = std::move(img.shadow);
  f.partCoverage = std::move(img.partCoverage);
  f.albedo = std::move(img.albedo);
  f.partNames = std::move(partNames);
  f.worldToCamera = worldToCamera(camera);
  f.worldToNdc = worldToNdc(camera, img.width, img.height);
  f.frame = s.frame;
  f.t = s.t;
  f.source = s.source;
  f.target = s.target;
  f.version = kVersion;
  writeExr(result.outputPath, f);
  if (!result.previewPath.empty()) writeImage8(result.previewPath, composite(f));
  if (!s.report.empty()) {
    Vec3 eye = camera.position, at = camera.lookAt;
    nlohmann::json r = {
        {"format", "charmix.render-report/1"},
        {"input", s.input},
        {"output", result.outputPath},
        {"triangles", result.triangles},
        {"labelled", !mesh.labels.empty()},
        {"image", {{"width", f.width}, {"height", f.height}, {"spp", s.options.samplesPerPixel},
                   {"seed", s.options.seed}}},
        {"material", materialName(s.options.material)},
        {"coloured", !mesh.colors.empty()},
        {"camera", {{"position", {eye.x, eye.y, eye.z}}, {"look_at", {at.x, at.y, at.z}},
                    {"fov", camera.fovY}}},
        {"frame", s.frame},
        {"t", s.t},
        {"seconds", result.seconds},
        {"rays", result.rays},
        {"rays_per_second", result.seconds > 0 ? result.rays / result.seconds : 0.0}};
    writeFileAtomic(s.report, r.dump(2) + "\n");
  }
  return result;
}

}  // namespace charmix
