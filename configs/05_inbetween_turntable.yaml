# 05 — one in-between character, half CesiumMan and half the Quaternius knight, posed
# mid-stride (frame 12 of CesiumMan's walk on every frame), seen on a turntable.
#   charmix-shot run configs/05_inbetween_turntable.yaml -j 2
version: 1
name: inbetween_turntable
source: ../tests/data/characters/cesium_man/CesiumMan.glb
target: ../tests/data/characters/quaternius_knight/KnightCharacter.gltf
animation:
  clip: "source:#0"           # CesiumMan's walk has no name
  hold_frame: 12              # every frame holds this pose; the camera does the moving
frames: {start: 0, end: 35}
t: 0.5                        # a constant
voxel: {resolution: 128}
camera: {turntable: 36, elevation: 15}
render: {width: 960, height: 540, spp: 16, material: albedo}
output: renders/inbetween_turntable/clay.####.exr
