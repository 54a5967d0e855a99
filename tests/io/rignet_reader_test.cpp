#include <gtest/gtest.h>

#include "core/errors.h"
#include "io/character_reader.h"
#include "testkit/temp_dir.h"

namespace charmix {
namespace {

using testing::TempDir;

// Two quads along +y skinned to a two-joint chain, with a third joint off the tree.
void writeRignet(const TempDir& dir, const std::string& extraRig = "") {
  testing::writeText(dir.file("m.obj"),
                     "v -0.1 0 0\nv 0.1 0 0\nv 0.1 1 0\nv -0.1 1 0\nv 0.1 2 0\nv -0.1 2 0\n"
                     "f 1 2 3\nf 1 3 4\nf 4/1 3/2 5/3 6/4\n");
  testing::writeText(dir.file("m_rig.txt"),
                     "joints hip 0 0 0\njoints knee 0 1 0\njoints ik 0.5 0 0\nroot hip\n"
                     "skin 0 hip 1\nskin 1 hip 0.5 knee 0.5\nskin 2 knee 1.0\nskin 3 knee 1\n"
                     "skin 4 knee 2\nskin 5 knee 1\nhier hip knee\n" + extraRig);
}

TEST(RignetReader, ReadsJointsHierarchySkinAndForest) {
  TempDir dir;
  writeRignet(dir);
  Character ch = loadCharacter(dir.file("m.obj"));
  ASSERT_EQ(ch.skeleton.size(), 3);
  EXPECT_EQ(ch.skeleton.bones[0].name, "hip");
  EXPECT_EQ(ch.skeleton.bones[1].parent, 0);
  EXPECT_EQ(ch.skeleton.bones[2].name, "ik");  // extra root of the forest
  EXPECT_EQ(ch.skeleton.bones[2].parent, -1);
  EXPECT_EQ(ch.mesh.triangles.size(), 4u);  // the quad is fanned
  EXPECT_EQ(ch.mesh.labels[0], 0);
  EXPECT_EQ(ch.mesh.labels[2], 1);
  EXPECT_EQ(ch.source.format, "rignet");
  // Tie at vertex 1 (0.5/0.5) goes to the lower bone index.
  EXPECT_EQ(ch.mesh.labels[1], 0);
  EXPECT_NEAR(ch.skeleton.bones[0].tail.y, 1, 1e-12);
}

TEST(RignetReader, RejectsUnknownJointAndCycle) {
  {
    TempDir dir;
    writeRignet(dir, "skin 0 nobody 1\n");
    EXPECT_THROW(loadCharacter(dir.file("m.obj")), InputError);
  }
  {
    TempDir dir;
    writeRignet(dir, "hier knee ik\nhier ik hip\n");
    EXPECT_THROW(loadCharacter(dir.file("m.obj")), InputError);
  }
}

}  // namespace
}  // namespace charmix
