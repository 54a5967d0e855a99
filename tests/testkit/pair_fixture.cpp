#include "testkit/pair_fixture.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "io/correspondence_json.h"
#include "segment/segment.h"
#include "testkit/procedural_gltf.h"

namespace charmix::testing {

std::unique_ptr<SegmentedPair> makeSegmentedPair(const std::string& sourceFile,
                                                 const std::string& targetFile,
                                                 const std::string& correspondOptions) {
  auto p = std::make_unique<SegmentedPair>();
  const std::string bin = CHARMIX_BIN_DIR, data = std::string(CHARMIX_TEST_DATA) + "/characters/";
  p->sourceRig = p->dir.file("source/rig.json");
  p->targetRig = p->dir.file("target/rig.json");
  p->correspondence = p->dir.file("correspondence.json");
  std::string err;
  auto run = [&](const std::string& cmd) {
    if (runCommand(cmd, nullptr, &err) != 0) {
      std::fprintf(stderr, "fixture failed: %s\n%s\n", cmd.c_str(), err.c_str());
      std::abort();
    }
  };
  run(bin + "/charmix-segment " + data + sourceFile + " -o " + p->dir.file("source") + " --no-preview");
  run(bin + "/charmix-segment " + data + targetFile + " -o " + p->dir.file("target") + " --no-preview");
  run(bin + "/charmix-correspond " + p->sourceRig + " " + p->targetRig + " -o " +
      p->correspondence + (correspondOptions.empty() ? "" : " " + correspondOptions));
  return p;
}

Voxelized segmentAndVoxelize(const std::string& input, const std::string& outDir) {
  Voxelized v;
  SegmentSettings seg;
  seg.input = input;
  seg.outputDir = outDir;
  seg.preview = false;
  v.segment = runSegment(seg);
  VoxelizeSettings vs;
  vs.rigPath = v.segment.rigPath;
  vs.outputPath = v.parts = outDir + "/parts.vdb";
  v.voxelize = runVoxelize(vs);
  return v;
}

SegmentedPair& foxToMan() {
  static std::unique_ptr<SegmentedPair> p = makeSegmentedPair("fox/Fox.glb", "cesium_man/CesiumMan.glb");
  return *p;
}

std::unique_ptr<SegmentedPair> makeChainAgainstSingleBone(bool animate) {
  auto p = std::make_unique<SegmentedPair>();
  ProcCharacter two;
  two.joints = {{"a", -1, Trs{{0, 0, 0}, {}, {1, 1, 1}}}, {"b", 0, Trs{{0, 1, 0}, {}, {1, 1, 1}}}};
  two.parts = {{{0, 0, 0}, {0, 1, 0}, 0.1, 0, 0}, {{0, 1, 0}, {0, 2.6, 0}, 0.2, 1, 0}};
  if (animate) {
    float s = float(std::sin(M_PI / 8)), c = float(std::cos(M_PI / 8));
    two.channels = {{1, "rotation", "LINEAR", {{0.f, {0, 0, 0, 1}}, {1.f, {s, 0, 0, c}}}},
                    {0, "rotation", "LINEAR", {{0.f, {0, 0, 0, 1}}, {1.f, {0, 0, s, c}}}}};
  }
  writeProceduralGltf(threeJointChain(), p->dir.file("three.gltf"));
  writeProceduralGltf(two, p->dir.file("two.gltf"));
  for (const char* n : {"three", "two"}) {
    SegmentSettings s;
    s.input = p->dir.file(std::string(n) + ".gltf");
    s.outputDir = p->dir.file(n);
    s.preview = false;
    runSegment(s);
  }
  p->sourceRig = p->dir.file("three/rig.json");
  p->targetRig = p->dir.file("two/rig.json");
  p->correspondence = p->dir.file("corr.json");
  Correspondence c;
  c.source = {"three", p->sourceRig, 3};
  c.target = {"two", p->targetRig, 2};
  c.pairs = {{"one_to_one", {"j0"}, {"a"}, -1}, {"one_to_many", {"j1", "j2"}, {"b"}, -1}};
  writeCorrespondenceJson(p->correspondence, c);
  return p;
}

}  // namespace charmix::testing
