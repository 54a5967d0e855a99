# 03 — the paper's Fig. 1 (bottom) and Fig. 9: the fox's run cycle on the unified
# skeleton while t ramps smoothly from the fox (t = 0) to CesiumMan (t = 1).
#   charmix-shot run configs/03_fox_run_to_man.yaml -j 2
version: 1
name: fox_run_to_man
source: ../tests/data/characters/fox/Fox.glb
target: ../tests/data/characters/cesium_man/CesiumMan.glb
correspondence: auto
animation:
  clip: "source:Run"          # the fox's clips: Survey, Walk, Run
  loop: true
  fps: 24
  root_motion: remove         # run on the spot, so the automatic camera keeps it framed
frames: {start: 0, end: 47}
t:
  keys:
    - [0, 0.0, smoothstep]    # eases out of the fox and into the man
    - [47, 1.0]
voxel: {resolution: 128}
blend: {mode: revoxelize}
camera: {azimuth: 60, elevation: 10}
render: {width: 960, height: 540, spp: 16, material: albedo}
