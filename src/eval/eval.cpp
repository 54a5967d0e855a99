#include "eval/eval.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "core/errors.h"
#include "core/skeleton.h"
#include "core/version.h"
#include "io/file_bytes.h"
#include "io/json_fields.h"
#include "io/ply.h"

namespace charmix {
namespace {

void checkSettings(const EvalSettings& s) {
  const bool skin = !s.skin.character.empty();
  if (skin && !s.b.empty()) throw ConfigError("--skin stands for --b: give one of them");
  if (!s.writeSkinned.empty() && !skin) throw ConfigError("--write-skinned needs --skin");
  if (skin && s.a.empty() && s.writeSkinned.empty())
    throw ConfigError("--skin needs --a to compare with, or --write-skinned");
  if (!skin && (!s.skin.clip.empty() || s.skin.frame != 0))
    throw ConfigError("--clip and --frame need --skin");
  if (!s.b.empty() && s.a.empty()) throw ConfigError("--b needs --a");
  if (s.a.empty() && s.correspondence.empty() && s.alphaA.empty() && !skin)
    throw ConfigError(
        "nothing to measure: give --a (and --b), --correspondence with --labels, or --alpha-a with "
        "--alpha-b");
  if (s.correspondence.empty() != s.labels.empty())
    throw ConfigError("--correspondence and --labels go together");
  if (s.alphaA.empty() != s.alphaB.empty())
    throw ConfigError("--alpha-a and --alpha-b go together");
  if (!(s.voxelSize >= 0)) throw ConfigError("--voxel-size must be positive");
  if (s.samples < 1) throw ConfigError("--samples must be at least 1");
  if (!(s.scaleA > 0 && std::isfinite(s.scaleA))) throw ConfigError("--scale-a must be positive");
  if (!(s.scaleB > 0 && std::isfinite(s.scaleB))) throw ConfigError("--scale-b must be positive");
  if (s.scaleB != 1 && s.b.empty() && s.skin.character.empty())
    throw ConfigError("--scale-b needs --b or --skin");
  if (!(s.alphaThreshold > 0 && s.alphaThreshold < 1))
    throw ConfigError("--alpha-threshold must lie in (0, 1)");
}

ShapeReport measureShape(const EvalSurface& s) {
  ShapeReport r;
  r.file = s.file;
  r.vertices = static_cast<int>(s.positions.size());
  r.triangles = static_cast<int>(s.triangles.size());
  r.area = surfaceArea(s);
  r.volume = enclosedVolume(s);
  r.components = surfaceComponents(s);
  return r;
}

double largestExtent(const EvalSurface& s, Box* box) {
  for (const Vec3& p : s.positions) box->extend(p);
  Vec3 e = box->extents();
  return std::max({e.x, e.y, e.z});
}

nlohmann::ordered_json statsJson(const DistanceStats& d, double voxel) {
  nlohmann::ordered_json j;
  j["mean"] = d.mean;
  j["p90"] = d.p90;
  j["p95"] = d.p95;
  j["p99"] = d.p99;
  j["max"] = d.max;
  j["mean_voxels"] = d.mean / voxel;
  j["p90_voxels"] = d.p90 / voxel;
  j["p95_voxels"] = d.p95 / voxel;
  j["p99_voxels"] = d.p99 / voxel;
  j["max_voxels"] = d.max / voxel;
  j["share_beyond_3_voxels"] = d.farShare;
  j["samples"] = d.samples;
  return j;
}

nlohmann::ordered_json shapeJson(const ShapeReport& s) {
  nlohmann::ordered_json j;
  j["file"] = s.file;
  j["vertices"] = s.vertices;
  j["triangles"] = s.triangles;
  j["area"] = s.area;
  j["volume"] = s.volume;
  j["components"] = s.components.total;
  j["solid_components"] = s.components.solids;
  j["solid_components_of_a_voxel"] = s.solidsOfAVoxel;
  j["inner_pockets"] = s.components.pockets;
  j["inner_pocket_area"] = s.components.pocketArea;
  j["inner_pocket_area_share"] = s.components.pocketAreaShare;
  std::vector<double> top(
      s.components.volumes.begin(),
      s.components.volumes.begin() + std::min<size_t>(8, s.components.volumes.size()));
  j["largest_component_volumes"] = top;
  return j;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

EvalReport runEval(const EvalSettings& s) {
  checkSettings(s);
  if (!s.output.empty()) checkReplaceable(s.output, kEvalFormat, s.force);
  const auto start = std::chrono::steady_clock::now();
  EvalReport r;
  r.settings = s;

  // Read every input before measuring anything, so a bad one fails fast.
  std::optional<EvalSurface> a, b;
  if (!s.writeSkinned.empty()) checkReplaceable(s.writeSkinned, kPlyMarker, s.force);
  if (!s.a.empty()) a = loadEvalSurface(s.a);
  if (!s.b.empty()) b = loadEvalSurface(s.b);
  // A skinned mesh intersects itself where a joint bends (a limb's skin pushed into the
  // body); the surface inside its own solid is measured from nowhere.
  const bool skinned = !s.skin.character.empty();
  if (skinned) {
    SkinnedReference ref = skinReference(s.skin);
    r.skinnedClip = ref.clip;
    r.skinnedTime = ref.time;
    if (!s.writeSkinned.empty()) {
      PlyMesh m;
      m.positions = ref.surface.positions;
      m.triangles = ref.surface.triangles;
      writePly(s.writeSkinned, m,
               "skinned " + s.skin.character + " clip " + ref.clip + " time " +
                   fmt("%.6g", ref.time) + " s");
    }
    if (a) b = std::move(ref.surface);
  }
  auto scale = [](EvalSurface& surface, double f) {
    if (f == 1) return;
    for (Vec3& p : surface.positions) p = p * f;
    surface.voxelSize *= f;
  };
  if (a) scale(*a, s.scaleA);
  if (b) scale(*b, s.scaleB);
  auto normalise = [](EvalSurface& surface) {
    Box box;
    for (const Vec3& p : surface.positions) box.extend(p);
    const double height = box.extents().y;
    if (!(height > 0)) throw InputError(surface.file, "vertex", "no height to normalise by");
    const Vec3 c = box.center();
    for (Vec3& p : surface.positions) p = (p - c) / height;
    surface.voxelSize = 0;
  };
  if (s.normalise) {
    if (a) normalise(*a);
    if (b) normalise(*b);
  }
  std::optional<Correspondence> corr;
  std::optional<CorrespondenceLabels> labels;
  if (!s.correspondence.empty()) {
    corr = readCorrespondenceJson(s.correspondence);
    labels = readCorrespondenceLabels(s.labels);
    checkLabelsMatch(*labels, *corr);
  }
  std::optional<ExrFrame> fa, fb;
  if (!s.alphaA.empty()) {
    fa = readExr(s.alphaA);
    fb = readExr(s.alphaB);
  }

  if (a) {
    if (s.voxelSize > 0) {
      r.voxelSize = s.voxelSize;
      r.voxelSizeFrom = "--voxel-size";
    } else if (a->voxelSize > 0) {
      r.voxelSize = a->voxelSize;
      r.voxelSizeFrom = s.a;
    } else if (b && b->voxelSize > 0) {
      r.voxelSize = b->voxelSize;
      r.voxelSizeFrom = s.b;
    } else {
      Box box;
      double e = largestExtent(*a, &box);
      if (b) e = largestExtent(*b, &box);
      r.voxelSize = e / 128;
      r.voxelSizeFrom = "1/128 of the largest extent";
      if (!(r.voxelSize > 0)) throw InputError(s.a, "vertex", "the surfaces have no extent");
    }
    auto countSolids = [&](ShapeReport& shape) {
      const double v = r.voxelSize * r.voxelSize * r.voxelSize;
      shape.solidsOfAVoxel = static_cast<int>(std::count_if(shape.components.volumes.begin(),
                                                            shape.components.volumes.end(),
                                                            [v](double x) { return x >= v; }));
    };
    r.shapeA = measureShape(*a);
    countSolids(*r.shapeA);
    if (b) {
      r.shapeB = measureShape(*b);
      countSolids(*r.shapeB);
      r.farDistance = EvalReport::kFarVoxels * r.voxelSize;
      if (s.dropPockets)
        // Not from a skinned reference: a game mesh's inside-out shell (a mirrored bone of a
        // skeleton) has a negative volume like a pocket, and its outer surface is taken by
        // the winding number instead.
        r.distance = chamferDistance(withoutPockets(*a, &r.pocketsDroppedA),
                                     skinned ? *b : withoutPockets(*b, &r.pocketsDroppedB),
                                     s.samples, r.farDistance, skinned);
      else
        r.distance = chamferDistance(*a, *b, s.samples, r.farDistance, skinned);
    }
  }
  if (corr) r.labels = scoreCorrespondence(*labels, *corr);
  if (fa) r.silhouette = silhouetteOverlap(*fa, *fb, s.alphaThreshold, s.alphaB);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!s.output.empty()) writeFileAtomic(s.output, dumpReadable(evalReportJson(r)) + "\n");
  return r;
}

nlohmann::ordered_json evalReportJson(const EvalReport& r) {
  nlohmann::ordered_json j;
  j["format"] = kEvalFormat;
  j["version"] = kVersion;
  if (r.shapeA) {
    j["voxel_size"] = r.voxelSize;
    j["voxel_size_from"] = r.voxelSizeFrom;
    if (r.settings.scaleA != 1) j["scale_a"] = r.settings.scaleA;
    if (r.settings.scaleB != 1) j["scale_b"] = r.settings.scaleB;
    if (r.settings.normalise) j["normalised"] = "bounding-box centre, unit height";
    j["a"] = shapeJson(*r.shapeA);
  }
  if (r.shapeB) j["b"] = shapeJson(*r.shapeB);
  if (r.skinnedClip) {
    nlohmann::ordered_json k;
    k["character"] = r.settings.skin.character;
    k["clip"] = *r.skinnedClip;
    k["frame"] = r.settings.skin.frame;
    k["fps"] = r.settings.skin.fps;
    k["loop"] = r.settings.skin.loop;
    k["keep_root_motion"] = r.settings.skin.keepRootMotion;
    k["time"] = r.skinnedTime;
    k["skinning"] = "glTF linear blend skinning, the clip's node world matrices";
    if (!r.settings.writeSkinned.empty()) k["written"] = r.settings.writeSkinned;
    j["skinned_b"] = k;
  }
  if (r.distance) {
    const ChamferDistance& d = *r.distance;
    nlohmann::ordered_json c;
    c["mean"] = d.mean();
    c["p90"] = d.p90();
    c["p95"] = d.p95();
    c["p99"] = d.p99();
    c["max"] = d.max();
    c["mean_voxels"] = d.mean() / r.voxelSize;
    c["p90_voxels"] = d.p90() / r.voxelSize;
    c["p95_voxels"] = d.p95() / r.voxelSize;
    c["p99_voxels"] = d.p99() / r.voxelSize;
    c["max_voxels"] = d.max() / r.voxelSize;
    c["beyond_distance"] = r.farDistance;
    c["inner_pockets_left_out"] = r.settings.dropPockets;
    if (r.settings.dropPockets) {
      c["pockets_dropped"] = {{"a", r.pocketsDroppedA}, {"b", r.pocketsDroppedB}};
      c["pocket_area_share"] = {{"a", r.shapeA->components.pocketAreaShare},
                                {"b", r.shapeB->components.pocketAreaShare}};
    }
    // From the skinned reference only its outer surface is measured (b's samples inside
    // its own solid are left out): their share.
    c["b_inside_itself_share"] = d.bInnerShare;
    c["a_to_b"] = statsJson(d.aToB, r.voxelSize);
    c["b_to_a"] = statsJson(d.bToA, r.voxelSize);
    j["chamfer"] = c;
  }
  if (r.labels) {
    nlohmann::ordered_json c;
    c["correspondence"] = r.settings.correspondence;
    c["labels"] = r.settings.labels;
    c["bones_right"] = r.labels->bonesRight;
    c["bones"] = r.labels->bones;
    c["bone_accuracy"] = r.labels->bones ? double(r.labels->bonesRight) / r.labels->bones : 0.0;
    c["fully_right"] = r.labels->fullyRight();
    c["wrong"] = r.labels->wrong;
    c["lost"] = r.labels->lost;
    j["correspondence"] = c;
  }
  if (r.silhouette) {
    const SilhouetteOverlap& o = *r.silhouette;
    nlohmann::ordered_json c;
    c["a"] = r.settings.alphaA;
    c["b"] = r.settings.alphaB;
    c["threshold"] = r.settings.alphaThreshold;
    c["iou"] = o.iou;
    c["soft_iou"] = o.softIou;
    c["pixels_a"] = o.pixelsA;
    c["pixels_b"] = o.pixelsB;
    c["intersection"] = o.intersection;
    c["union"] = o.unions;
    j["silhouette"] = c;
  }
  j["seconds"] = r.seconds;
  return j;
}

std::string evalTable(const EvalReport& r) {
  std::ostringstream o;
  auto row = [&](const std::string& name, const std::string& a, const std::string& b = "") {
    char buf[512];
    std::snprintf(buf, sizeof buf, "  %-26s %16s %16s\n", name.c_str(), a.c_str(), b.c_str());
    o << buf;
  };
  if (r.shapeA) {
    o << "shape (world units)\n";
    row("", "a", r.shapeB ? "b" : "");
    auto both = [&](const char* name, auto get, const char* f) {
      row(name, fmt(f, get(*r.shapeA)), r.shapeB ? fmt(f, get(*r.shapeB)) : "");
    };
    both(
        "triangles", [](const ShapeReport& s) { return double(s.triangles); }, "%.0f");
    both(
        "area", [](const ShapeReport& s) { return s.area; }, "%.6g");
    both(
        "enclosed volume", [](const ShapeReport& s) { return s.volume; }, "%.6g");
    both(
        "components", [](const ShapeReport& s) { return double(s.components.total); }, "%.0f");
    both(
        "  solid", [](const ShapeReport& s) { return double(s.components.solids); }, "%.0f");
    both(
        "    of a voxel or more", [](const ShapeReport& s) { return double(s.solidsOfAVoxel); },
        "%.0f");
    both(
        "  inner pockets", [](const ShapeReport& s) { return double(s.components.pockets); },
        "%.0f");
    both(
        "  pocket share of area", [](const ShapeReport& s) { return s.components.pocketAreaShare; },
        "%.4f");
    o << "  a: " << r.shapeA->file << "\n";
    if (r.shapeB) o << "  b: " << r.shapeB->file << "\n";
    if (r.skinnedClip)
      o << "     skinned by " << *r.skinnedClip << " at " << fmt("%.6g", r.skinnedTime) << " s\n";
  }
  if (r.skinnedClip && !r.shapeA)
    o << "skinned " << r.settings.skin.character << " by " << *r.skinnedClip << " at "
      << fmt("%.6g", r.skinnedTime) << " s\n";
  if (r.distance) {
    const ChamferDistance& d = *r.distance;
    const double h = r.voxelSize;
    o << "distance (voxel " << fmt("%.6g", h) << " world units, from " << r.voxelSizeFrom << ")";
    if (r.settings.dropPockets)
      o << ", outer surfaces (" << r.pocketsDroppedA << " + " << r.pocketsDroppedB
        << " inner pockets left out)";
    o << "\n";
    row("", "world", "voxels");
    auto line = [&](const std::string& name, double v) {
      row(name, fmt("%.6g", v), fmt("%.4f", v / h));
    };
    auto share = [&](const std::string& name, double v) { row(name, fmt("%.4f", v)); };
    line("a->b mean", d.aToB.mean);
    line("a->b p90", d.aToB.p90);
    line("a->b p95", d.aToB.p95);
    line("a->b p99", d.aToB.p99);
    line("a->b max", d.aToB.max);
    share("a->b share beyond 3 voxels", d.aToB.farShare);
    line("b->a mean", d.bToA.mean);
    line("b->a p90", d.bToA.p90);
    line("b->a p95", d.bToA.p95);
    line("b->a p99", d.bToA.p99);
    line("b->a max", d.bToA.max);
    share("b->a share beyond 3 voxels", d.bToA.farShare);
    if (r.skinnedClip) share("b inside itself, left out", d.bInnerShare);
    line("chamfer mean", d.mean());
    line("chamfer p95", d.p95());
    line("hausdorff", d.max());
  }
  if (r.labels) {
    const LabelScore& l = *r.labels;
    o << "correspondence vs labels\n";
    row("bones right", std::to_string(l.bonesRight) + "/" + std::to_string(l.bones),
        fmt("%.1f%%", l.bones ? 100.0 * l.bonesRight / l.bones : 0.0));
    row("fully right", l.fullyRight() ? "yes" : "no");
    for (const std::string& w : l.wrong) o << "    wrong " << w << "\n";
    for (const std::string& w : l.lost) o << "    lost " << w << "\n";
  }
  if (r.silhouette) {
    const SilhouetteOverlap& s = *r.silhouette;
    o << "silhouette (alpha > " << fmt("%g", r.settings.alphaThreshold) << ")\n";
    row("IoU", fmt("%.4f", s.iou));
    row("soft IoU", fmt("%.4f", s.softIou));
    row("pixels a / b", std::to_string(s.pixelsA), std::to_string(s.pixelsB));
  }
  return o.str();
}

}  // namespace charmix
