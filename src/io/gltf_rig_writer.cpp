#include "io/gltf_rig_writer.h"

#include <tiny_gltf.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/errors.h"
#include "io/file_bytes.h"
#include "core/version.h"

namespace charmix {
namespace {

int addView(tinygltf::Model& m, const void* data, size_t bytes, int target) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = buf.size();
  v.byteLength = bytes;
  if (target) v.target = target;
  buf.resize(buf.size() + bytes);
  std::memcpy(buf.data() + v.byteOffset, data, bytes);
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int addAccessor(tinygltf::Model& m, int view, size_t count, int type, int ctype) {
  tinygltf::Accessor a;
  a.bufferView = view;
  a.count = count;
  a.type = type;
  a.componentType = ctype;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

}  // namespace

void writeRigGlb(const std::string& path, const RigExport& rig) {
  if (rig.joints.empty()) throw IoError(path, "no joints to export");
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.asset.generator = std::string("charmix ") + kVersion;
  m.buffers.resize(1);
  const int nj = static_cast<int>(rig.joints.size());
  // Node 0 is the armature; joints follow as nodes 1..nj with local TRS.
  m.nodes.resize(1 + nj);
  m.nodes[0].name = "Armature";
  std::vector<float> ibm;
  for (int j = 0; j < nj; ++j) {
    const RigExport::Joint& jt = rig.joints[j];
    Mat4 local = jt.parent >= 0 ? inverseAffine(rig.joints[jt.parent].world) * jt.world : jt.world;
    Trs trs = decompose(local);
    tinygltf::Node& n = m.nodes[1 + j];
    n.name = jt.name;
    n.translation = {trs.translation.x, trs.translation.y, trs.translation.z};
    n.rotation = {trs.rotation.x, trs.rotation.y, trs.rotation.z, trs.rotation.w};
    m.nodes[jt.parent >= 0 ? 1 + jt.parent : 0].children.push_back(1 + j);
    Mat4 inv = inverseAffine(jt.world);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) ibm.push_back(static_cast<float>(inv.m[c][r]));
  }
  tinygltf::Skin skin;
  skin.name = "rig";
  for (int j = 0; j < nj; ++j) skin.joints.push_back(1 + j);
  skin.skeleton = 0;  // the armature node: a common root even when the joints form a forest
  skin.inverseBindMatrices =
      addAccessor(m, addView(m, ibm.data(), ibm.size() * 4, 0), nj, TINYGLTF_TYPE_MAT4,
                  TINYGLTF_COMPONENT_TYPE_FLOAT);
  m.skins.push_back(skin);

  if (!rig.positions.empty()) {
    std::vector<float> pos;
    std::vector<uint16_t> joints;
    std::vector<float> weights;
    for (size_t v = 0; v < rig.positions.size(); ++v) {
      Vec3 p = rig.positions[v];
      pos.insert(pos.end(), {float(p.x), float(p.y), float(p.z)});
      joints.insert(joints.end(), {uint16_t(rig.vertexJoint[v]), 0, 0, 0});
      weights.insert(weights.end(), {1.f, 0.f, 0.f, 0.f});
    }
    std::vector<uint32_t> idx;
    for (const auto& t : rig.triangles) idx.insert(idx.end(), {uint32_t(t[0]), uint32_t(t[1]), uint32_t(t[2])});
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    int pa = addAccessor(m, addView(m, pos.data(), pos.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                         rig.positions.size(), TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT);
    // Bounds from the float values actually stored, as the validator checks.
    std::vector<double> lo(3, 1e300), hi(3, -1e300);
    for (size_t i = 0; i < pos.size(); ++i) {
      lo[i % 3] = std::min(lo[i % 3], double(pos[i]));
      hi[i % 3] = std::max(hi[i % 3], double(pos[i]));
    }
    m.accessors[pa].minValues = lo;
    m.accessors[pa].maxValues = hi;
    prim.attributes["POSITION"] = pa;
    prim.attributes["JOINTS_0"] =
        addAccessor(m, addView(m, joints.data(), joints.size() * 2, TINYGLTF_TARGET_ARRAY_BUFFER),
                    rig.positions.size(), TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
    prim.attributes["WEIGHTS_0"] =
        addAccessor(m, addView(m, weights.data(), weights.size() * 4, TINYGLTF_TARGET_ARRAY_BUFFER),
                    rig.positions.size(), TINYGLTF_TYPE_VEC4, TINYGLTF_COMPONENT_TYPE_FLOAT);
    prim.indices = addAccessor(
        m, addView(m, idx.data(), idx.size() * 4, TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER), idx.size(),
        TINYGLTF_TYPE_SCALAR, TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);
    tinygltf::Mesh mesh;
    mesh.name = rig.meshName;
    mesh.primitives.push_back(prim);
    m.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = rig.meshName;
    node.mesh = 0;
    node.skin = 0;
    m.nodes.push_back(node);
  }
  tinygltf::Scene scene;
  scene.nodes = {0};
  if (!rig.positions.empty()) scene.nodes.push_back(static_cast<int>(m.nodes.size()) - 1);
  m.scenes.push_back(scene);
  m.defaultScene = 0;

  // Into memory first: TinyGLTF's file writer does not check its writes, so a full disk
  // left a cut .glb behind; AtomicFile::write() checks each one.
  std::ostringstream bytes;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToStream(&m, bytes, false, true))
    throw IoError(path, "cannot write glTF");
  AtomicFile out(path);
  out.write(bytes.str());
  out.commit();
}

}  // namespace charmix
