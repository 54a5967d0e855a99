# 04 — a quadruped into a biped: the Quaternius horse's walk while t ramps linearly to
# the KayKit knight. Rigid blending (the only mode so far) detaches parts that IK helper
# bones drive once the pose reaches the other character.
#   charmix-shot run configs/04_horse_walk_to_knight.yaml -j 2
version: 1
name: horse_walk_to_knight
source: ../tests/data/characters/quaternius_horse/Horse.gltf
target: ../tests/data/characters/kaykit_knight/Knight.glb
animation: {clip: "source:Walk", fps: 24}
frames: {start: 0, end: 47}
t: {keys: [[0, 0.0, linear], [47, 1.0]]}
voxel: {resolution: 128}
camera: auto
render: {width: 960, height: 540, spp: 16, material: albedo}
