/// @file eval.h
/// @brief charmix-eval: measurements of stage outputs read from files — Chamfer distance
/// between meshes and/or level sets, enclosed volume, area and connected components,
/// correspondence accuracy against a label file, silhouette IoU of two rendered frames —
/// as a JSON report (format "charmix.eval/1") and a readable table.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/correspondence_score.h"
#include "eval/silhouette.h"
#include "eval/skinned_reference.h"
#include "eval/surface_distance.h"
#include "eval/surface_measures.h"

namespace charmix {

inline constexpr const char* kEvalFormat = "charmix.eval/1";

struct EvalSettings {
  std::string a, b;      ///< surfaces (.ply / .vdb); b needs a; both give the Chamfer distance
  /// A character skinned by one of its own clips (skin.character non-empty) stands for b:
  /// the reference that does not go through the unified rig.
  SkinReferenceSettings skin;
  std::string writeSkinned;  ///< the skinned mesh as .ply ("" none); needs skin
  double voxelSize = 0;  ///< world units per voxel for voxel figures; 0: from a level set
                         ///< input, else 1/128 of the inputs' largest extent
  int samples = 50000;   ///< area-uniform points per surface for the Chamfer distance
  /// Distances between the outer surfaces only: sealed inner pockets (negative-volume
  /// components, e.g. cavities between capped parts of a blend) are left out.
  bool dropPockets = false;
  /// Positions of a / b are multiplied by these about the world origin before anything is
  /// measured (and a level set's voxel size with them): shapes compared at a common size,
  /// e.g. the steps of a blend whose height changes with t.
  double scaleA = 1, scaleB = 1;
  /// Each surface moved to its bounding box's centre and scaled to unit height (Y extent)
  /// first, after the scales: shapes compared whatever their place and size (methods that
  /// put an in-between at different places compare alike). Voxel figures then use 1/128.
  bool normalise = false;
  std::string correspondence, labels;  ///< correspondence.json scored against a label file
  std::string alphaA, alphaB;          ///< two EXR frames (charmix-render) for silhouette IoU
  double alphaThreshold = 0.5;         ///< coverage above which a pixel is inside
  std::string output;                  ///< JSON report to write ("" none)
  bool force = false;                  ///< replace files charmix did not write
};

struct ShapeReport {
  std::string file;
  int vertices = 0, triangles = 0;
  double area = 0, volume = 0;  ///< world units squared / cubed
  SurfaceComponents components;
  /// Solid pieces enclosing at least a voxel's volume (the report's voxel size): the
  /// pieces a viewer sees, without the specks that meshing leaves.
  int solidsOfAVoxel = 0;
};

struct EvalReport {
  EvalSettings settings;
  double voxelSize = 0;
  std::string voxelSizeFrom;  ///< where voxelSize came from
  std::optional<ShapeReport> shapeA, shapeB;
  std::optional<ChamferDistance> distance;
  int pocketsDroppedA = 0, pocketsDroppedB = 0;  ///< with settings.dropPockets
  /// Distances farther than this count as far (DistanceStats::farShare), world units.
  double farDistance = 0;
  static constexpr double kFarVoxels = 3;  ///< farDistance in voxels
  std::optional<std::string> skinnedClip;  ///< with --skin: the clip ("rest" without one)
  double skinnedTime = 0;                  ///< with --skin: clip time, seconds
  std::optional<LabelScore> labels;
  std::optional<SilhouetteOverlap> silhouette;
  double seconds = 0;
};

/// Reads every input, checks them, measures, and writes the JSON report (atomically) when
/// settings.output is set. Nothing is written unless every input is good.
/// @throws ConfigError (flags), InputError (inputs, naming file and field), IoError.
EvalReport runEval(const EvalSettings& settings);

/// The report as JSON ("format": "charmix.eval/1"); distances in world units and voxels.
nlohmann::ordered_json evalReportJson(const EvalReport& report);

/// The report as an aligned plain-text table.
std::string evalTable(const EvalReport& report);

}  // namespace charmix
