# 01 — the smallest shot: CesiumMan's walk on the unified skeleton while t ramps from
# CesiumMan (t = 0) to the Quaternius knight (t = 1) over 3 frames, at preview size.
# On 2 cores it takes well under a minute (tests/shot runs a shot like it end to end).
#   charmix-shot run configs/01_tiny_walk_t_ramp.yaml -j 2
# Paths below are relative to this file; outputs go to build/tiny_walk/ and
# renders/tiny_walk/ under the folder you run from.
version: 1
name: tiny_walk
source: ../tests/data/characters/cesium_man/CesiumMan.glb
target: ../tests/data/characters/quaternius_knight/KnightCharacter.gltf
correspondence: auto          # or a correspondence.json you edited
animation:
  clip: "source:#0"           # CesiumMan's walk has no name: refer to it by index
  loop: true
  fps: 30
frames: {start: 0, end: 2}    # inclusive
t:
  keys:                       # [frame, t, interpolation of the span that starts here]
    - [0, 0.0, linear]
    - [2, 1.0, linear]
voxel: {resolution: 48}       # voxels across each character's largest extent
blend: {mode: revoxelize}
camera: auto                  # framed automatically, 35° azimuth
render: {width: 160, height: 90, spp: 4, material: parts}
# output defaults to renders/<name>/beauty.####.exr
