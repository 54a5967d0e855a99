# 02 — the paper's Fig. 1 (top): the rest pose while t steps from the fox (t = 0) to
# CesiumMan (t = 1) in five held steps, the camera orbiting once over the shot.
#   charmix-shot run configs/02_turntable_t_sweep.yaml -j 2
# Preview faster with overrides: --set render.spp=4 --set voxel.resolution=64
version: 1
name: turntable_t_sweep
source: ../tests/data/characters/fox/Fox.glb              # centimetres; fine, costs scale per character
target: ../tests/data/characters/cesium_man/CesiumMan.glb
correspondence: auto
# no animation: every frame shows the rest pose
frames: {start: 0, end: 47}
t:
  keys:                       # hold: t jumps at each key, a step every ~10 frames
    - [0, 0.0, hold]
    - [10, 0.25, hold]
    - [20, 0.5, hold]
    - [30, 0.75, hold]
    - [40, 1.0, hold]
voxel: {resolution: 128}
camera: {turntable: 48, elevation: 12}   # frames per revolution
render: {width: 960, height: 540, spp: 16, material: albedo}
