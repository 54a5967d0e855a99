#include "testkit/procedural_gltf.h"

#include "core/skeleton.h"

#include <tiny_gltf.h>

#include <cmath>

#include <cstring>
#include <stdexcept>

namespace charmix::testing {
namespace {

int addBlob(tinygltf::Model& m, const void* data, size_t bytes) {
  auto& buf = m.buffers[0].data;
  while (buf.size() % 4) buf.push_back(0);
  size_t off = buf.size();
  buf.resize(off + bytes);
  std::memcpy(buf.data() + off, data, bytes);
  tinygltf::BufferView v;
  v.buffer = 0;
  v.byteOffset = off;
  v.byteLength = bytes;
  m.bufferViews.push_back(v);
  return static_cast<int>(m.bufferViews.size()) - 1;
}

int addAccessor(tinygltf::Model& m, const void* data, size_t count, int type, int ctype,
                size_t elemBytes) {
  tinygltf::Accessor a;
  a.bufferView = addBlob(m, data, count * elemBytes);
  a.count = count;
  a.type = type;
  a.componentType = ctype;
  m.accessors.push_back(a);
  return static_cast<int>(m.accessors.size()) - 1;
}

void boxAround(Vec3 a, Vec3 b, double r, std::vector<Vec3>* pos, std::vector<uint32_t>* idx) {
  Vec3 d = normalize(b - a);
  Vec3 up = std::abs(d.y) < 0.9 ? Vec3{0, 1, 0} : Vec3{1, 0, 0};
  Vec3 u = normalize(cross(d, up)) * r, w = normalize(cross(d, normalize(cross(d, up)))) * r;
  uint32_t base = static_cast<uint32_t>(pos->size());
  for (int end = 0; end < 2; ++end)
    for (int k = 0; k < 4; ++k) {
      double su = (k == 0 || k == 3) ? -1 : 1, sw = (k < 2) ? -1 : 1;
      pos->push_back((end ? b : a) + u * su + w * sw);
    }
  const uint32_t f[12][3] = {{0, 2, 1}, {0, 3, 2}, {4, 5, 6}, {4, 6, 7}, {0, 1, 5}, {0, 5, 4},
                             {1, 2, 6}, {1, 6, 5}, {2, 3, 7}, {2, 7, 6}, {3, 0, 4}, {3, 4, 7}};
  for (auto& t : f)
    for (int k = 0; k < 3; ++k) idx->push_back(base + t[k]);
}

void setTrs(tinygltf::Node& n, const Trs& t, bool asMatrix) {
  if (asMatrix) {
    Mat4 m = toMat4(t);
    n.matrix.resize(16);
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) n.matrix[c * 4 + r] = m.m[c][r];
    return;
  }
  n.translation = {t.translation.x, t.translation.y, t.translation.z};
  n.rotation = {t.rotation.x, t.rotation.y, t.rotation.z, t.rotation.w};
  n.scale = {t.scale.x, t.scale.y, t.scale.z};
}

}  // namespace

void writeProceduralGltf(const ProcCharacter& c, const std::string& path, bool embedBuffers) {
  tinygltf::Model m;
  m.asset.version = "2.0";
  m.buffers.resize(1);
  if (!embedBuffers) m.buffers[0].uri = "buffer.bin";
  const int nj = static_cast<int>(c.joints.size());
  // node 0: the non-joint root; nodes 1..nj: joints; then rigid mesh nodes and the mesh node.
  m.nodes.resize(1 + nj);
  setTrs(m.nodes[0], c.rootNode, false);
  m.nodes[0].name = "Armature";
  std::vector<Mat4> world(nj);
  Mat4 rootWorld = toMat4(c.rootNode);
  for (int j = 0; j < nj; ++j) {
    const ProcJoint& pj = c.joints[j];
    tinygltf::Node& n = m.nodes[1 + j];
    n.name = pj.name;
    setTrs(n, pj.local, pj.writeAsMatrix);
    int parentNode = pj.parent >= 0 ? 1 + pj.parent : 0;
    m.nodes[parentNode].children.push_back(1 + j);
    world[j] = (pj.parent >= 0 ? world[pj.parent] : rootWorld) * toMat4(pj.local);
  }
  std::vector<double> ibm;
  for (int j = 0; j < nj; ++j) {
    Mat4 inv = inverseAffine(world[j]) * c.meshSpace;
    for (int col = 0; col < 4; ++col)
      for (int r = 0; r < 4; ++r) ibm.push_back(inv.m[col][r]);
  }
  std::vector<float> ibmf(ibm.begin(), ibm.end());
  int ibmAcc = addAccessor(m, ibmf.data(), nj, TINYGLTF_TYPE_MAT4, TINYGLTF_COMPONENT_TYPE_FLOAT, 64);
  for (int s = 0; s < c.skins; ++s) {
    tinygltf::Skin skin;
    skin.name = "skin" + std::to_string(s);
    for (int j = 0; j < nj; ++j) skin.joints.push_back(1 + j);
    skin.inverseBindMatrices = ibmAcc;
    m.skins.push_back(skin);
  }
  Mat4 toMesh = inverseAffine(c.meshSpace);
  for (size_t pi = 0; pi < c.parts.size(); ++pi) {
    const ProcPart& part = c.parts[pi];
    std::vector<Vec3> p;
    std::vector<uint32_t> idx;
    boxAround(part.from, part.to, part.radius, &p, &idx);
    std::vector<float> pos;
    Mat4 space = part.skin >= 0 ? toMesh : inverseAffine(world[part.joint]);
    for (Vec3 v : p) {
      Vec3 q = transformPoint(space, v);
      pos.insert(pos.end(), {float(q.x), float(q.y), float(q.z)});
    }
    tinygltf::Primitive prim;
    prim.mode = TINYGLTF_MODE_TRIANGLES;
    prim.attributes["POSITION"] =
        addAccessor(m, pos.data(), p.size(), TINYGLTF_TYPE_VEC3, TINYGLTF_COMPONENT_TYPE_FLOAT, 12);
    Box bb;
    for (Vec3 v : p) bb.extend(transformPoint(space, v));
    m.accessors[prim.attributes["POSITION"]].minValues = {bb.min.x, bb.min.y, bb.min.z};
    m.accessors[prim.attributes["POSITION"]].maxValues = {bb.max.x, bb.max.y, bb.max.z};
    prim.indices = addAccessor(m, idx.data(), idx.size(), TINYGLTF_TYPE_SCALAR,
                               TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT, 4);
    if (part.skin >= 0) {
      std::vector<uint16_t> joints(p.size() * 4, 0);
      std::vector<float> weights(p.size() * 4, 0.f);
      for (size_t v = 0; v < p.size(); ++v) {
        joints[v * 4] = static_cast<uint16_t>(part.joint);
        weights[v * 4] = 1.f;
      }
      prim.attributes["JOINTS_0"] = addAccessor(m, joints.data(), p.size(), TINYGLTF_TYPE_VEC4,
                                                TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT, 8);
      prim.attributes["WEIGHTS_0"] = addAccessor(m, weights.data(), p.size(), TINYGLTF_TYPE_VEC4,
                                                 TINYGLTF_COMPONENT_TYPE_FLOAT, 16);
    }
    tinygltf::Mesh mesh;
    mesh.name = "part" + std::to_string(pi);
    mesh.primitives.push_back(prim);
    m.meshes.push_back(mesh);
    tinygltf::Node node;
    node.name = "mesh" + std::to_string(pi);
    node.mesh = static_cast<int>(m.meshes.size()) - 1;
    int nodeIndex = static_cast<int>(m.nodes.size());
    if (part.skin >= 0) {
      node.skin = part.skin;
      m.nodes.push_back(node);
      m.nodes[0].children.push_back(nodeIndex);
    } else {
      m.nodes.push_back(node);
      m.nodes[1 + part.joint].children.push_back(nodeIndex);
    }
  }
  if (!c.channels.empty()) {
    tinygltf::Animation anim;
    anim.name = "Clip0";
    for (const ProcChannel& ch : c.channels) {
      std::vector<float> times, values;
      for (const ProcKey& k : ch.keys) {
        times.push_back(k.time);
        values.insert(values.end(), k.value.begin(), k.value.end());
      }
      int comps = ch.path == "rotation" ? 4 : 3;
      int per = ch.interpolation == "CUBICSPLINE" ? 3 : 1;
      tinygltf::AnimationSampler s;
      s.input = addAccessor(m, times.data(), times.size(), TINYGLTF_TYPE_SCALAR,
                            TINYGLTF_COMPONENT_TYPE_FLOAT, 4);
      m.accessors[s.input].minValues = {times.front()};
      m.accessors[s.input].maxValues = {times.back()};
      s.output = addAccessor(m, values.data(), values.size() / comps,
                             comps == 4 ? TINYGLTF_TYPE_VEC4 : TINYGLTF_TYPE_VEC3,
                             TINYGLTF_COMPONENT_TYPE_FLOAT, comps * 4);
      (void)per;
      s.interpolation = ch.interpolation;
      anim.samplers.push_back(s);
      tinygltf::AnimationChannel chan;
      chan.sampler = static_cast<int>(anim.samplers.size()) - 1;
      chan.target_node = 1 + ch.joint;
      chan.target_path = ch.path;
      anim.channels.push_back(chan);
    }
    m.animations.push_back(anim);
  }
  tinygltf::Scene scene;
  scene.nodes = {0};
  m.scenes.push_back(scene);
  m.defaultScene = 0;
  tinygltf::TinyGLTF writer;
  if (!writer.WriteGltfSceneToFile(&m, path, true, embedBuffers, true, false))
    throw std::runtime_error("cannot write " + path);
}

ProcCharacter threeJointChain() {
  ProcCharacter c;
  c.joints = {{"j0", -1, Trs{{0, 0, 0}, {}, {1, 1, 1}}},
              {"j1", 0, Trs{{0, 1, 0}, {}, {1, 1, 1}}},
              {"j2", 1, Trs{{0, 1, 0}, {}, {1, 1, 1}}}};
  c.parts = {{{0, 0, 0}, {0, 1, 0}, 0.1, 0, 0},
             {{0, 1, 0}, {0, 2, 0}, 0.1, 1, 0},
             {{0, 2, 0}, {0, 2.6, 0}, 0.1, 2, 0}};
  return c;
}

ProcCharacter branchingBiped() {
  ProcCharacter c;
  Trs id{};
  auto at = [](Vec3 t) { return Trs{t, {}, {1, 1, 1}}; };
  c.joints = {{"root", -1, at({0, 0, 0})},       {"chest", 0, at({0, 1, 0})},
              {"neck", 1, at({0, 0.5, 0})},      {"neck_end", 2, at({0, 0.3, 0})},
              {"armL", 1, at({0.5, 0, 0})},      {"handL", 4, at({0.5, 0, 0})},
              {"armR", 1, at({-0.5, 0, 0})}};
  (void)id;
  c.parts = {{{0, 0, 0}, {0, 1, 0}, 0.15, 0, 0},     {{0, 1, 0}, {0, 1.5, 0}, 0.2, 1, 0},
             {{0, 1.5, 0}, {0, 1.8, 0}, 0.08, 2, 0}, {{0.5, 1, 0}, {1, 1, 0}, 0.05, 4, 0},
             {{1, 1, 0}, {1.2, 1, 0}, 0.05, 5, 0},   {{-0.5, 1, 0}, {-1, 1, 0}, 0.05, 6, 0}};
  return c;
}

}  // namespace charmix::testing
