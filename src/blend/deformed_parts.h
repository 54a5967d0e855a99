/// @file deformed_parts.h
/// @brief Parts deformed by a pose (paper §7.3, supplement §3), for the blend modes that do
/// better than moving each part rigidly with its bone.
///
/// Both modes start from the character skinned under the posed transforms of its own bones
/// (linear blend skinning, as glTF does) and carry each part's posed patch back into its
/// bone's rest frame: x_rest = R_b P_b^-1 x_posed, with R_b the rest and P_b the posed
/// bone-local -> world transform. A part that moves rigidly with its bone comes back
/// exactly onto its rest patch; what remains is the skinning deformation near joints.
///  - revoxelize: those patches are closed and voxelized again (the voxelize stage's own
///    per-part step, at the rest parts' voxel size), each grown by a few voxels within
///    the skinned character's whole solid (voxelize/whole_solid.h): the parts add up to
///    the posed character, with no cracks between their caps. The default mode.
///  - advect: the rest-pose fields are kept and the query point is moved instead. Per part,
///    a radial basis function (phi(r) = r^3 plus an affine term) interpolates the
///    displacement from deformed to rest position over a subsample of the patch's vertices;
///    a query point p in the deformed bone-local space samples the rest field at
///    p + RBF(p). (The supplement writes p' = p + RBF(V' - V, p); carrying a deformed-space
///    point to the rest field needs the displacement V - V' placed at the deformed
///    positions V', which is what is interpolated here.) The RBF is tabulated on a lattice
///    of 3-voxel spacing over the part's padded box and read trilinearly.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "core/character.h"
#include "core/math.h"
#include "io/vdb_parts.h"
#include "voxelize/whole_solid.h"

namespace charmix {

struct RigFile;

/// One character under one pose, with its parts deformed.
class DeformedCharacter {
 public:
  /// @param rigPath the character's rig.json; its source file is re-read (and its hash checked)
  /// @param posed posed bone-local -> world transforms of the rig's bones (pose.json)
  /// @param rest the character's rest part fields (parts.vdb)
  /// @param padVoxels how far (in part voxels) the advection lattice reaches beyond each part
  /// @throws InputError when the source changed since segmentation or the pose does not fit
  DeformedCharacter(const std::string& rigPath, const std::vector<Mat4>& posed,
                    const PartFieldSet& rest, double padVoxels);
  ~DeformedCharacter();

  /// revoxelize: the deformed parts voxelized, one grid per rest part, same names, each
  /// grown by `overlapVoxels` within the whole skinned solid (a negative value: the
  /// closed patches as they are).
  PartFieldSet revoxelize(double overlapVoxels = kPartOverlapVoxels) const;

  /// advect: sets up the per-part displacement fields (once).
  void prepareAdvection();
  /// advect: the rest bone-local point whose field value part `part` (an index into
  /// `rest`) has at deformed bone-local point `local`. Requires prepareAdvection().
  Vec3 advect(int part, Vec3 local) const;

  /// Bone-local box of part `part`'s deformed vertices (those labelled with its bone; empty
  /// when it has none).
  const Box& deformedBox(int part) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace charmix
