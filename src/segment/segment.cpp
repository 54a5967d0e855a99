#include "segment/segment.h"

#include <filesystem>

#include "core/errors.h"
#include "core/texture.h"
#include "io/character_reader.h"
#include "io/file_bytes.h"
#include "io/ply.h"
#include "io/rig_json.h"
#include "segment/part_preview.h"

namespace charmix {

SegmentResult runSegment(const SegmentSettings& s) {
  namespace fs = std::filesystem;
  SegmentResult r;
  r.character = loadCharacter(s.input, true);  // all validation happens before any write
  r.warnings = r.character.warnings;
  const Character& ch = r.character;

  std::error_code ec;
  fs::create_directories(s.outputDir, ec);
  if (ec) throw IoError(s.outputDir, "cannot create folder: " + ec.message());
  r.rigPath = (fs::path(s.outputDir) / "rig.json").string();
  r.meshPath = (fs::path(s.outputDir) / "rest.ply").string();
  checkReplaceable(r.rigPath, kRigFormat, s.force);
  checkReplaceable(r.meshPath, kPlyMarker, s.force);
  if (s.preview) checkReplaceable((fs::path(s.outputDir) / "parts.png").string(), "", s.force);

  PlyMesh ply;
  ply.positions = ch.mesh.positions;
  ply.triangles = ch.mesh.triangles;
  ply.labels = ch.mesh.labels;
  for (const Vec3& c : ch.mesh.baseColours) ply.colors.push_back(linearToSrgb8(c));
  writePly(r.meshPath, ply,
           "rest pose of " + ch.name + ", vertex colour = base colour (sRGB), vertex property bone = part label");

  if (s.preview) {
    r.previewPath = (fs::path(s.outputDir) / "parts.png").string();
    writeImage8(r.previewPath, renderPartPreview(ch, s.previewSize));
  }
  RigFile rig = makeRigFile(ch, "rest.ply");
  rig.meshColours = "base";
  writeRigJson(r.rigPath, rig);  // last: its presence means done
  return r;
}

}  // namespace charmix
