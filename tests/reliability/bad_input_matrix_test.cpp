// Every executable against hostile inputs, table-driven: corrupt and truncated files of
// every format, wrong JSON types and missing fields, unknown bones, non-finite numbers,
// empty meshes, bad flags and budgets. Each case fixes the exact outcome: exit 2 (3 where
// the feature is unsupported) with one stderr line naming the file and the field, no
// output and no temporary left behind, within a time bound; never a signal or a hang.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "reliability/reliability_kit.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::TempDir;

/// One hostile input. Paths in `command`, `file` and the mutation are relative to the
/// case folder `D`, a copy of the base chain (see reliability_kit.h); `{D}` in `command`
/// becomes its absolute path and `{BIN}` the executables' folder.
struct Case {
  std::string name;
  std::string command;
  std::function<void(const std::string& D)> mutate;
  int code = 2;
  std::string file;   ///< must appear in the message (absolute); empty: a flag error
  std::string field;  ///< must appear in the message; empty: the whole file is bad
  std::string outputs = "out";  ///< folder that must stay empty (absent or no files)
};

void editJson(const std::string& path, const std::function<void(json&)>& f) {
  json j = json::parse(testing::readText(path));
  f(j);
  testing::writeText(path, j.dump(1));
}

/// A JSON number too large for a double: parses as infinity where the parser allows it.
void putHuge(const std::string& path, const std::string& key) {
  // First numeric element after the key.
  std::string s = testing::readText(path);
  size_t at = s.find("\"" + key + "\"");
  ASSERT_NE(at, std::string::npos) << key << " not in " << path;
  size_t num = s.find_first_of("-0123456789", s.find(':', at));
  size_t end = s.find_first_not_of("-+.eE0123456789", num);
  s.replace(num, end - num, "1e999");
  testing::writeText(path, s);
}

/// Overwrites the first float after a binary PLY's header with NaN.
void nanFirstPlyFloat(const std::string& path) {
  std::string s = testing::readText(path);
  size_t at = s.find("end_header\n");
  ASSERT_NE(at, std::string::npos);
  float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&s[at + 11], &nan, 4);
  testing::writeText(path, s);
}

const char* kRignetObj =
    "v -0.1 0 0\nv 0.1 0 0\nv 0.1 1 0\nv -0.1 1 0\nv 0.1 2 0\nv -0.1 2 0\n"
    "f 1 2 3\nf 1 3 4\nf 4 3 5\nf 4 5 6\n";
const char* kRignetRig =
    "joints hip 0 0 0\njoints knee 0 1 0\nroot hip\n"
    "skin 0 hip 1\nskin 1 hip 1\nskin 2 knee 1\nskin 3 knee 1\nskin 4 knee 1\nskin 5 knee 1\n"
    "hier hip knee\n";

void rignet(const std::string& D, const std::string& obj, const std::string& rig) {
  testing::writeText(D + "/m.obj", obj);
  testing::writeText(D + "/m_rig.txt", rig);
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  size_t at = s.find(from);
  if (at != std::string::npos) s.replace(at, from.size(), to);
  return s;
}

std::vector<Case> cases() {
  const std::string seg = "{BIN}/charmix-segment ", vox = "{BIN}/charmix-voxelize {D}/src/rig.json -o {D}/out/parts.vdb --resolution 32 ";
  const std::string cor = "{BIN}/charmix-correspond {D}/src/rig.json {D}/dst/rig.json -o {D}/out/corr.json ";
  const std::string uni = "{BIN}/charmix-unify {D}/corr.json --t 0.5 -o {D}/out/unified.json ";
  const std::string pos = "{BIN}/charmix-pose {D}/unified.json -o {D}/out/pose.json ";
  const std::string ble = "{BIN}/charmix-blend --pose {D}/pose.json -o {D}/out/frame.vdb --mesh {D}/out/frame.ply ";
  const std::string ren = "{BIN}/charmix-render --width 32 --height 18 --spp 1 -o {D}/out/frame.exr ";
  const std::string shot = "{BIN}/charmix-shot plan {D}/shot.yaml";  // run in {D}
  const std::string gltf = "src.gltf";
  auto segOf = [&](const std::string& f) { return seg + "{D}/" + f + " -o {D}/out --no-preview"; };
  auto writeShot = [](const std::string& D, const std::string& body) {
    testing::writeText(D + "/shot.yaml", body);
  };
  const std::string goodShot =
      "version: 1\nname: s\nsource: src.gltf\ntarget: dst.gltf\nframes: {start: 0, end: 2}\n"
      "t: {keys: [[0, 0.0, linear], [2, 1.0, linear]]}\nvoxel: {resolution: 32}\n"
      "render: {width: 32, height: 18, spp: 1}\n";

  std::vector<Case> c;
  // ---- charmix-segment: glTF
  c.push_back({"segment_empty_glb", segOf("e.glb"),
               [](const std::string& D) { testing::writeText(D + "/e.glb", ""); }, 2, "e.glb", ""});
  c.push_back({"segment_truncated_gltf", segOf(gltf),
               [=](const std::string& D) { testing::truncateFile(D + "/" + gltf, 0.5); }, 2, gltf, ""});
  c.push_back({"segment_truncated_glb", segOf("t.glb"),
               [](const std::string& D) {
                 std::string glb = testing::readText(std::string(CHARMIX_TEST_DATA) + "/characters/fox/Fox.glb");
                 testing::writeText(D + "/t.glb", glb.substr(0, glb.size() * 3 / 4));
               },
               2, "t.glb", ""});
  c.push_back({"segment_random_glb", segOf("r.glb"),
               [](const std::string& D) { testing::randomBytes(D + "/r.glb", 3000, 11); }, 2, "r.glb", ""});
  c.push_back({"segment_glb_magic_then_junk", segOf("m.glb"),
               [](const std::string& D) {
                 std::string s = "glTF";
                 s += std::string("\x02\0\0\0\xff\xff\xff\x7f", 8) + std::string(64, '\x11');
                 testing::writeText(D + "/m.glb", s);
               },
               2, "m.glb", ""});
  c.push_back({"segment_nodes_wrong_type", segOf(gltf),
               [=](const std::string& D) { editJson(D + "/" + gltf, [](json& j) { j["nodes"] = "x"; }); },
               2, gltf, ""});
  c.push_back({"segment_missing_skins", segOf(gltf),
               [=](const std::string& D) { editJson(D + "/" + gltf, [](json& j) { j.erase("skins"); }); },
               2, gltf, "skins"});
  c.push_back({"segment_skin_unknown_joint", segOf(gltf),
               [=](const std::string& D) {
                 editJson(D + "/" + gltf, [](json& j) { j["skins"][0]["joints"].push_back(999); });
               },
               2, gltf, "skins"});
  c.push_back({"segment_inf_translation", segOf(gltf),
               [=](const std::string& D) {
                 editJson(D + "/" + gltf, [](json& j) { j["nodes"][2]["translation"] = {0, 1, 0}; });
                 putHuge(D + "/" + gltf, "translation");
               },
               2, gltf, "1e999"});
  c.push_back({"segment_empty_mesh", segOf(gltf),
               [=](const std::string& D) {
                 editJson(D + "/" + gltf, [](json& j) {
                   for (auto& p : j["meshes"][0]["primitives"])
                     for (auto& [k, a] : p["attributes"].items()) j["accessors"][a.get<int>()]["count"] = 0;
                 });
               },
               2, gltf, ""});
  c.push_back({"segment_accessor_wrong_type", segOf(gltf),
               [=](const std::string& D) {
                 editJson(D + "/" + gltf, [](json& j) {
                   int a = j["meshes"][0]["primitives"][0]["attributes"]["POSITION"];
                   j["accessors"][a]["type"] = "VEC2";
                 });
               },
               2, gltf, "accessors["});
  c.push_back({"segment_side_buffer_truncated", segOf("side.gltf"),
               [](const std::string& D) {
                 testing::writeProceduralGltf(testing::threeJointChain(), D + "/side.gltf", false);
                 testing::truncateFile(D + "/buffer.bin", 0.5);
               },
               2, "side.gltf", "buffer"});
  // ---- charmix-segment: RigNet
  c.push_back({"segment_rignet_unknown_bone", segOf("m.obj"),
               [](const std::string& D) { rignet(D, kRignetObj, std::string(kRignetRig) + "skin 1 nobody 1\n"); },
               2, "m_rig.txt", "skin"});
  c.push_back({"segment_rignet_truncated_rig", segOf("m.obj"),
               [](const std::string& D) { rignet(D, kRignetObj, "joints hip 0 0 0\njoints knee 0 1"); },
               2, "m_rig.txt", "joints"});
  c.push_back({"segment_rignet_nan_joint", segOf("m.obj"),
               [](const std::string& D) { rignet(D, kRignetObj, replaced(kRignetRig, "knee 0 1 0", "knee 0 nan 0")); },
               2, "m_rig.txt", "joints"});
  c.push_back({"segment_rignet_face_out_of_range", segOf("m.obj"),
               [](const std::string& D) { rignet(D, std::string(kRignetObj) + "f 1 2 99\n", kRignetRig); },
               2, "m.obj", "f"});
  c.push_back({"segment_rignet_nan_vertex", segOf("m.obj"),
               [](const std::string& D) { rignet(D, replaced(kRignetObj, "v 0.1 1 0", "v 0.1 inf 0"), kRignetRig); },
               2, "m.obj", ""});
  c.push_back({"segment_rignet_empty_mesh", segOf("m.obj"),
               [](const std::string& D) { rignet(D, "# nothing\n", kRignetRig); }, 2, "m.obj", ""});
  c.push_back({"segment_bad_flag_value", seg + "{D}/src.gltf -o {D}/out --preview-size abc", nullptr, 2, "",
               "--preview-size"});
  c.push_back({"segment_bad_threads", seg + "{D}/src.gltf -o {D}/out --threads -1", nullptr, 2, "", "--threads"});

  // ---- charmix-voxelize: rig.json, rest.ply, budget
  const std::string rig = "src/rig.json", ply = "src/rest.ply";
  c.push_back({"voxelize_truncated_rig", vox, [=](const std::string& D) { testing::truncateFile(D + "/" + rig, 0.6); },
               2, rig, ""});
  c.push_back({"voxelize_rig_not_json", vox, [=](const std::string& D) { testing::randomBytes(D + "/" + rig, 500, 3); },
               2, rig, ""});
  c.push_back({"voxelize_bones_wrong_type", vox,
               [=](const std::string& D) { editJson(D + "/" + rig, [](json& j) { j["bones"] = "x"; }); }, 2, rig,
               "bones"});
  c.push_back({"voxelize_missing_format", vox,
               [=](const std::string& D) { editJson(D + "/" + rig, [](json& j) { j.erase("format"); }); }, 2, rig,
               "format"});
  c.push_back({"voxelize_missing_bone_head", vox,
               [=](const std::string& D) { editJson(D + "/" + rig, [](json& j) { j["bones"][1].erase("head"); }); },
               2, rig, "head"});
  c.push_back({"voxelize_unknown_parent_bone", vox,
               [=](const std::string& D) { editJson(D + "/" + rig, [](json& j) { j["bones"][1]["parent"] = "nobody"; }); },
               2, rig, "parent"});
  c.push_back({"voxelize_label_out_of_range", vox,
               [=](const std::string& D) { editJson(D + "/" + rig, [](json& j) { j["labels"][0] = 99; }); }, 2, rig,
               "labels"});
  c.push_back({"voxelize_inf_head", vox, [=](const std::string& D) { putHuge(D + "/" + rig, "head"); }, 2, rig, "1e999"});
  c.push_back({"voxelize_null_head", vox,
               [=](const std::string& D) { editJson(D + "/" + rig, [](json& j) { j["bones"][0]["head"][1] = nullptr; }); },
               2, rig, "head"});
  c.push_back({"voxelize_missing_mesh", vox, [=](const std::string& D) { fs::remove(D + "/" + ply); }, 2, ply, ""});
  c.push_back({"voxelize_truncated_mesh", vox, [=](const std::string& D) { testing::truncateFile(D + "/" + ply, 0.7); },
               2, ply, ""});
  c.push_back({"voxelize_nan_mesh_vertex", vox, [=](const std::string& D) { nanFirstPlyFloat(D + "/" + ply); }, 2, ply,
               "vertex"});
  c.push_back({"voxelize_over_budget_flag", vox + "--voxel-budget 1000", nullptr, 2, rig, "--resolution"});
  c.push_back({"voxelize_over_budget_env", "env CHARMIX_VOXEL_BUDGET=1000 " + vox, nullptr, 2, rig, "--resolution"});
  c.push_back({"voxelize_bad_budget_env", "env CHARMIX_VOXEL_BUDGET=lots " + vox, nullptr, 2, "", "CHARMIX_VOXEL_BUDGET"});
  c.push_back({"voxelize_bad_resolution", "{BIN}/charmix-voxelize {D}/src/rig.json -o {D}/out/parts.vdb --resolution=1e3",
               nullptr, 2, "", "--resolution"});
  c.push_back({"voxelize_resolution_out_of_range", "{BIN}/charmix-voxelize {D}/src/rig.json -o {D}/out/parts.vdb --resolution 100000",
               nullptr, 2, "", "--resolution"});

  // ---- charmix-correspond
  const std::string drig = "dst/rig.json";
  c.push_back({"correspond_truncated_rig", cor, [=](const std::string& D) { testing::truncateFile(D + "/" + drig, 0.3); },
               2, drig, ""});
  c.push_back({"correspond_bone_name_wrong_type", cor,
               [=](const std::string& D) { editJson(D + "/" + drig, [](json& j) { j["bones"][0]["name"] = 5; }); }, 2,
               drig, "name"});
  c.push_back({"correspond_inf_tail", cor, [=](const std::string& D) { putHuge(D + "/" + drig, "tail"); }, 2, drig,
               "1e999"});
  c.push_back({"correspond_edit_unknown_bone", cor + "--edit {D}/edits.json",
               [](const std::string& D) {
                 testing::writeText(D + "/edits.json",
                                    R"({"format": "charmix.correspondence-edits/1", "pairs": [{"source": ["nobody"], "target": ["root"]}]})");
               },
               2, "edits.json", "nobody"});
  c.push_back({"correspond_edit_wrong_format", cor + "--edit {D}/edits.json",
               [](const std::string& D) { testing::writeText(D + "/edits.json", R"({"format": "x", "pairs": []})"); }, 2,
               "edits.json", "format"});

  // ---- charmix-unify
  const std::string corr = "corr.json";
  c.push_back({"unify_truncated_correspondence", uni,
               [=](const std::string& D) { testing::truncateFile(D + "/" + corr, 0.5); }, 2, corr, ""});
  c.push_back({"unify_pairs_wrong_type", uni,
               [=](const std::string& D) { editJson(D + "/" + corr, [](json& j) { j["pairs"] = json::object(); }); }, 2,
               corr, "pairs"});
  c.push_back({"unify_unknown_bone", uni,
               [=](const std::string& D) {
                 editJson(D + "/" + corr, [](json& j) {
                   for (auto& p : j["pairs"])
                     if (!p["source"].empty()) {
                       p["source"][0] = "nobody";
                       break;
                     }
                 });
               },
               2, corr, "nobody"});
  c.push_back({"unify_bad_kind", uni,
               [=](const std::string& D) { editJson(D + "/" + corr, [](json& j) { j["pairs"][0]["kind"] = "one_to_three"; }); },
               2, corr, "kind"});
  c.push_back({"unify_missing_source", uni,
               [=](const std::string& D) { editJson(D + "/" + corr, [](json& j) { j.erase("source"); }); }, 2, corr,
               "source"});
  c.push_back({"unify_t_outside", "{BIN}/charmix-unify {D}/corr.json --t 2 -o {D}/out/unified.json", nullptr, 2, "", "--t"});
  c.push_back({"unify_t_nan", "{BIN}/charmix-unify {D}/corr.json --t nan -o {D}/out/unified.json", nullptr, 2, "", "--t"});

  // ---- charmix-pose
  const std::string un = "unified.json";
  c.push_back({"pose_truncated_unified", pos, [=](const std::string& D) { testing::truncateFile(D + "/" + un, 0.5); }, 2,
               un, ""});
  c.push_back({"pose_bones_wrong_type", pos,
               [=](const std::string& D) { editJson(D + "/" + un, [](json& j) { j["bones"] = 3; }); }, 2, un, "bones"});
  c.push_back({"pose_inf_head", pos, [=](const std::string& D) { putHuge(D + "/" + un, "head"); }, 2, un, "1e999"});
  c.push_back({"pose_unknown_clip", pos + "--clip source:NoSuchClip", nullptr, 2, "", "NoSuchClip"});
  c.push_back({"pose_negative_frame", pos + "--frame -1", nullptr, 2, "", "--frame"});
  c.push_back({"pose_missing_rig", pos, [](const std::string& D) { fs::remove(D + "/src/rig.json"); }, 2, "rig.json",
               ""});

  // ---- charmix-blend
  const std::string pj = "pose.json";
  c.push_back({"blend_truncated_pose", ble, [=](const std::string& D) { testing::truncateFile(D + "/" + pj, 0.5); }, 2,
               pj, ""});
  c.push_back({"blend_inf_delta", ble, [=](const std::string& D) { putHuge(D + "/" + pj, "delta"); }, 2, pj, "1e999"});
  c.push_back({"blend_unknown_bone", ble,
               [=](const std::string& D) { editJson(D + "/" + pj, [](json& j) { j["unified_bones"][0]["name"] = "nobody"; }); },
               2, pj, "unified_bones"});
  c.push_back({"blend_missing_unified", ble,
               [=](const std::string& D) { editJson(D + "/" + pj, [](json& j) { j.erase("unified"); }); }, 2, pj,
               "unified"});
  c.push_back({"blend_truncated_parts", ble,
               [](const std::string& D) { testing::truncateFile(D + "/src/parts.vdb", 0.5); }, 2, "src/parts.vdb", ""});
  c.push_back({"blend_random_parts", ble, [](const std::string& D) { testing::randomBytes(D + "/dst/parts.vdb", 4000, 5); },
               2, "dst/parts.vdb", ""});
  c.push_back({"blend_parts_not_parts", ble,
               [](const std::string& D) { fs::copy_file(D + "/frame.vdb", D + "/src/parts.vdb", fs::copy_options::overwrite_existing); },
               2, "src/parts.vdb", "format"});
  c.push_back({"blend_tiny_voxel_over_budget", ble + "--voxel-size 1e-6", nullptr, 2, pj, "--voxel-size"});
  c.push_back({"blend_over_budget_flag", ble + "--voxel-budget 1000", nullptr, 2, pj, "--voxel-size"});
  c.push_back({"blend_t_outside", ble + "--t 1.5", nullptr, 2, "", "--t"});
  c.push_back({"blend_unknown_mode", ble + "--mode melt", nullptr, 2, "", "--mode"});

  // ---- charmix-render
  c.push_back({"render_truncated_vdb", ren + "{D}/frame.vdb",
               [](const std::string& D) { testing::truncateFile(D + "/frame.vdb", 0.5); }, 2, "frame.vdb", ""});
  c.push_back({"render_random_vdb", ren + "{D}/frame.vdb",
               [](const std::string& D) { testing::randomBytes(D + "/frame.vdb", 4000, 9); }, 2, "frame.vdb", ""});
  c.push_back({"render_unknown_input_format", ren + "{D}/frame.exr", nullptr, 3, "frame.exr", ""});
  c.push_back({"render_empty_ply", ren + "{D}/frame.ply", [](const std::string& D) { testing::writeText(D + "/frame.ply", ""); },
               2, "frame.ply", ""});
  c.push_back({"render_truncated_ply", ren + "{D}/frame.ply",
               [](const std::string& D) { testing::truncateFile(D + "/frame.ply", 0.5); }, 2, "frame.ply", ""});
  c.push_back({"render_nan_ply", ren + "{D}/frame.ply", [](const std::string& D) { nanFirstPlyFloat(D + "/frame.ply"); }, 2,
               "frame.ply", "vertex"});
  c.push_back({"render_config_wrong_type", ren + "--config {D}/scene.yaml {D}/frame.vdb",
               [](const std::string& D) { testing::writeText(D + "/scene.yaml", "version: 1\nimage: {width: wide}\n"); }, 2,
               "scene.yaml", "image.width"});
  c.push_back({"render_config_truncated", ren + "--config {D}/scene.yaml {D}/frame.vdb",
               [](const std::string& D) { testing::writeText(D + "/scene.yaml", "version: 1\nimage: {width: 3"); }, 2, "scene.yaml",
               ""});
  c.push_back({"render_pixels_over_budget",
               "{BIN}/charmix-render --width 16384 --height 16384 -o {D}/out/frame.exr {D}/frame.vdb", nullptr, 2, "",
               "--width x --height"});
  c.push_back({"render_samples_over_budget",
               "{BIN}/charmix-render --width 7680 --height 4320 --spp 4096 -o {D}/out/frame.exr {D}/frame.vdb", nullptr,
               2, "", "--spp"});
  c.push_back({"render_zero_width", "{BIN}/charmix-render --width 0 -o {D}/out/frame.exr {D}/frame.vdb", nullptr, 2, "",
               "--width"});

  // ---- charmix-shot
  c.push_back({"shot_truncated_yaml", shot,
               [=](const std::string& D) { writeShot(D, goodShot.substr(0, goodShot.find("keys") + 12)); }, 2, "shot.yaml",
               ""});
  c.push_back({"shot_missing_version", shot,
               [=](const std::string& D) { writeShot(D, replaced(goodShot, "version: 1\n", "")); }, 2, "shot.yaml",
               "version"});
  c.push_back({"shot_unknown_key", shot,
               [=](const std::string& D) { writeShot(D, goodShot + "rendr: {spp: 4}\n"); }, 2, "shot.yaml", "rendr"});
  c.push_back({"shot_wrong_type", shot,
               [=](const std::string& D) { writeShot(D, replaced(goodShot, "start: 0", "start: zero")); }, 2, "shot.yaml",
               "frames.start"});
  c.push_back({"shot_missing_character", shot,
               [=](const std::string& D) { writeShot(D, replaced(goodShot, "src.gltf", "nope.glb")); }, 2, "shot.yaml",
               "source"});
  c.push_back({"shot_nan_t", shot,
               [=](const std::string& D) { writeShot(D, replaced(goodShot, "[2, 1.0,", "[2, .nan,")); }, 2, "shot.yaml",
               "t.keys"});
  // Strings a build file cannot carry, outputs outside the project, caps.
  c.push_back({"shot_newline_in_clip", shot,
               [=](const std::string& D) {
                 writeShot(D, goodShot + "animation: {clip: \"source:#0\\n  cmd = touch PWNED #\"}\n");
               },
               2, "shot.yaml", "animation.clip"});
  c.push_back({"shot_semicolon_in_character_path", shot,
               [=](const std::string& D) {
                 fs::copy_file(D + "/src.gltf", D + "/a;touch PWNED.gltf");
                 writeShot(D, replaced(goodShot, "src.gltf", "'a;touch PWNED.gltf'"));
               },
               2, "shot.yaml", "source"});
  c.push_back({"shot_output_outside_project", shot,
               [=](const std::string& D) { writeShot(D, goodShot + "output: ../../x/beauty.####.exr\n"); }, 2,
               "shot.yaml", "output"});
  c.push_back({"shot_absolute_output", shot,
               [=](const std::string& D) { writeShot(D, goodShot + "output: /tmp/charmix-x/beauty.####.exr\n"); }, 2,
               "shot.yaml", "output"});
  c.push_back({"shot_frames_over_cap", shot,
               [=](const std::string& D) { writeShot(D, replaced(goodShot, "end: 2}", "end: 1000000}")); }, 2,
               "shot.yaml", "frames.end"});
  c.push_back({"shot_render_over_budget", shot,
               [=](const std::string& D) {
                 writeShot(D, replaced(goodShot, "width: 32, height: 18", "width: 16384, height: 16384"));
               },
               2, "shot.yaml", "render.width"});
  c.push_back({"shot_fifo", shot,
               [](const std::string& D) {
                 fs::remove(D + "/shot.yaml");
                 ::mkfifo((D + "/shot.yaml").c_str(), 0644);
               },
               2, "shot.yaml", ""});
  for (Case& k : c)
    if (k.name.rfind("shot_", 0) == 0) k.outputs = "build";
  return c;
}

std::string expand(std::string s, const std::string& D) {
  for (auto [key, val] : {std::pair<std::string, std::string>{"{D}", D}, {"{BIN}", testing::binDir()}})
    for (size_t at; (at = s.find(key)) != std::string::npos;) s.replace(at, key.size(), val);
  return s;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsCleanlyNamingFileAndField) {
  const Case& k = GetParam();
  TempDir tmp;
  const std::string D = tmp.file("case");
  testing::copyTree(testing::baseChain(), D);
  fs::create_directories(D + "/out");  // outputs go here: it must stay empty
  if (k.mutate) k.mutate(D);
  if (::testing::Test::HasFatalFailure()) return;
  testing::Run r = testing::runBounded(expand(k.command, D), 120, D);
  EXPECT_FALSE(r.timedOut()) << "hung: " << k.command;
  EXPECT_FALSE(r.signalled()) << "killed by signal " << r.code - 128 << ": " << r.err;
  EXPECT_EQ(r.code, k.code) << r.err;
  std::printf("[ case ] %s: exit %d, %.2f s, %.0f MB: %s", k.name.c_str(), r.code, r.seconds,
              r.peakMegabytes, r.err.c_str());
  // Refused before anything input-sized is allocated or walked: a bounded cost, whatever
  // the file claims. (Under the sanitizers the shadow memory and the instrumentation
  // change both figures: measured there, not held.)
#ifndef CHARMIX_SANITIZED
  EXPECT_LE(r.peakMegabytes, 200) << k.command;
  EXPECT_LE(r.seconds, 1.0) << k.command;
#endif
  // Exactly one line on stderr, naming the file and the field.
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << r.err;
  if (!k.file.empty()) {
    std::string abs = k.file.find('/') == std::string::npos && !fs::exists(D + "/" + k.file)
                          ? k.file  // a file named by its name only (e.g. a side file)
                          : D + "/" + k.file;
    EXPECT_NE(r.err.find(abs), std::string::npos) << "does not name " << abs << ": " << r.err;
  }
  if (!k.field.empty()) {
    EXPECT_NE(r.err.find(k.field), std::string::npos) << "no field " << k.field << ": " << r.err;
  }
  // No output and no temporary anywhere.
  std::error_code ec;
  const std::string out = D + "/" + k.outputs;
  if (fs::exists(out, ec)) {
    for (const auto& e : fs::recursive_directory_iterator(out)) {
      EXPECT_FALSE(e.is_regular_file()) << "left behind: " << e.path();
    }
  }
  EXPECT_TRUE(testing::tempLeftovers(D).empty()) << testing::tempLeftovers(D).front();
}

INSTANTIATE_TEST_SUITE_P(Matrix, BadInput, ::testing::ValuesIn(cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return i.param.name; });

}  // namespace
}  // namespace charmix
