// charmix-render INPUT -o FRAME.exr: one frame of a level set (.vdb) or mesh (.ply).
#include <cstdio>
#include <sstream>

#include "core/cli.h"
#include "core/errors.h"
#include "render/render_stage.h"
#include "render/scene_config.h"

namespace {

charmix::Vec3 parseVec3(const charmix::CommandLine& cli, const std::string& name) {
  std::string v = cli.value(name);
  for (char& c : v)
    if (c == ',') c = ' ';
  std::istringstream in(v);
  charmix::Vec3 r;
  std::string rest;
  if (!(in >> r.x >> r.y >> r.z) || (in >> rest) || !charmix::isFinite(r))
    throw charmix::ConfigError("--" + name + ": '" + cli.value(name) + "' is not X,Y,Z");
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace charmix;
  return guardedMain("charmix-render", [&] {
    CommandLine cli(
        "charmix-render",
        "Renders a level set (.vdb: grid 'surface' or the first level set) or a mesh (.ply,\n"
        "optionally labelled by part) to a multi-part EXR (beauty RGBA, depth, normal, shadow,\n"
        "partid, CryptoBone Cryptomatte; docs/exr.md) and its plain RGBA copy NAME.rgba.exr.\n"
        "Settings come from --config YAML, then these flags override.\n"
        "Without a camera the character is framed automatically.",
        {"INPUT"},
        {{"output", "FRAME.exr", "", "output EXR (required); '####' becomes the frame number"},
         {"config", "YAML", "", "camera, lights, image and material (see scene_config.h)"},
         {"report", "JSON", "", "also write inputs, settings, timings and counts"},
         {"preview", "PNG", "", "also write an sRGB preview composited over a backdrop"},
         {"bones", "JSON", "", "unified.json or rig.json: bone names of the part labels (Cryptomatte)"},
         {"width", "N", "960", "image width, pixels"},
         {"height", "N", "540", "image height, pixels"},
         {"spp", "N", "16", "samples per pixel (4, 16, 64 stratify best)"},
         {"seed", "N", "1", "random seed; same seed, same image"},
         {"threads", "N", "0", "worker threads, 0 = all cores"},
         {"material", "NAME", "clay", "clay | parts (colour by part label) | albedo (the mesh's vertex colours)"},
         {"camera-position", "X,Y,Z", "", "pinhole camera position (needs --look-at)"},
         {"look-at", "X,Y,Z", "", "pinhole camera target"},
         {"fov", "DEG", "30", "vertical field of view"},
         {"turntable", "FRAMES", "", "orbit the character, FRAMES per revolution; --frame picks the angle"},
         {"azimuth", "DEG", "35", "auto/turntable start azimuth about +Y, 0 = front (+Z)"},
         {"elevation", "DEG", "12", "auto/turntable elevation above the horizon"},
         {"frame", "N", "0", "frame number (header metadata; turntable angle)"},
         {"t", "T", "0", "interpolation step (header metadata)"},
         {"source", "NAME", "", "source character name (header metadata)"},
         {"target", "NAME", "", "target character name (header metadata)"},
         {"sun-direction", "X,Y,Z", "-0.45,0.8,0.55", "direction towards the sun, world"},
         {"sun-intensity", "S", "1.5", "sun strength"},
         {"sky-intensity", "S", "1", "sky (or environment) strength"},
         {"environment", "HDR", "", "lat-long HDR environment image for the sky"},
         {"no-ground", "", "", "no ground plane (no shadow catcher, no bounce)"},
         {"force", "", "", "replace existing files that charmix did not write"},
         {"quiet", "", "", "print nothing on success"}});
    if (!cli.parse(argc, argv)) return 0;
    if (!cli.given("output")) throw ConfigError("-o FRAME.exr is required");
    if (cli.given("camera-position") != cli.given("look-at"))
      throw ConfigError("--camera-position and --look-at go together");
    if (cli.given("camera-position") && cli.given("turntable"))
      throw ConfigError("--camera-position and --turntable conflict: pick one camera");

    RenderSettings s;
    if (cli.given("config")) applySceneConfig(cli.value("config"), s);
    s.input = cli.positional()[0];
    s.output = cli.value("output");
    s.preview = cli.value("preview");
    s.report = cli.value("report");
    s.bones = cli.value("bones");
    s.force = cli.flag("force");
    RenderOptions& o = s.options;
    if (cli.given("width")) o.width = cli.integer("width", 1, 16384);
    if (cli.given("height")) o.height = cli.integer("height", 1, 16384);
    if (cli.given("spp")) o.samplesPerPixel = cli.integer("spp", 1, 4096);
    if (cli.given("seed")) o.seed = uint32_t(cli.number("seed", 0, 4294967295.0));
    if (cli.given("threads")) o.threads = cli.integer("threads", 0, 1024);
    if (cli.given("material")) {
      std::string m = cli.value("material");
      if (!parseMaterial(m, &o.material))
        throw ConfigError("--material: '" + m + "' is not clay, parts or albedo");
    }
    CameraSpec& c = s.camera;
    if (cli.given("camera-position")) {
      c.mode = CameraSpec::Mode::Pinhole;
      c.position = parseVec3(cli, "camera-position");
      c.lookAt = parseVec3(cli, "look-at");
    }
    if (cli.given("turntable")) {
      c.mode = CameraSpec::Mode::Turntable;
      c.frames = cli.integer("turntable", 1, 100000);
    }
    if (cli.given("fov")) c.fov = cli.number("fov", 1, 170);
    if (cli.given("azimuth")) c.azimuth = cli.number("azimuth", -3600, 3600);
    if (cli.given("elevation")) c.elevation = cli.number("elevation", -89, 89);
    if (cli.given("frame")) s.frame = cli.integer("frame", -1000000, 1000000);
    if (cli.given("t")) s.t = cli.number("t", -1e6, 1e6);
    if (cli.given("source")) s.source = cli.value("source");
    if (cli.given("target")) s.target = cli.value("target");
    Lighting& l = s.lighting;
    if (cli.given("sun-direction")) l.sunDirection = normalize(parseVec3(cli, "sun-direction"));
    if (cli.given("sun-intensity")) l.sunIntensity = cli.number("sun-intensity", 0, 1e6);
    if (cli.given("sky-intensity")) l.skyIntensity = cli.number("sky-intensity", 0, 1e6);
    if (cli.given("environment")) l.environment = cli.value("environment");
    if (cli.flag("no-ground")) l.ground = false;

    RenderResult r = runRender(s);
    if (!r.warning.empty()) std::fprintf(stderr, "charmix-render: warning: %s\n", r.warning.c_str());
    if (!cli.flag("quiet")) {
      std::printf("%d triangles, %dx%d at %d spp: %.3f s, %.1f Mrays/s\n", r.triangles, o.width,
                  o.height, o.samplesPerPixel, r.seconds, r.rays / r.seconds * 1e-6);
      std::printf("wrote %s\n", r.outputPath.c_str());
      if (!r.previewPath.empty()) std::printf("wrote %s\n", r.previewPath.c_str());
    }
    return 0;
  });
}
