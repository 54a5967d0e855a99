# 06 — charmix beside the rig-oblivious baselines (paper §8, Figs. 7-9): the same source,
# target and t ramp through charmix, sdf-lerp, levelset-morph and conv-wasserstein, each
# rendered with the same fixed camera, assembled into one labelled 2x2 grid per frame, the
# MP4 of the grids and a contact sheet with a row per method.
#   charmix-shot run configs/06_compare_baselines.yaml -j 2
# The baselines know nothing of the rigs: they morph the rest shapes. So a compare shot is
# a rest-pose shot (an animation.clip is refused) and the charmix column is the rest pose
# too: every column shows the same thing, an interpolation, and nothing else differs.
# 12 frames, 480x270 cells, 4 spp, baseline lattices of 48 points per rest height: 596 s
# with -j 2 on a shared 2-core machine, most of it the baselines (levelset-morph searches
# the whole morph at every t). Preview faster: --set compare.resolution=32 --set render.spp=1
version: 1
name: compare_baselines
source: ../tests/data/characters/cesium_man/CesiumMan.glb
target: ../tests/data/characters/kaykit_mannequin_medium/Rig_Medium_MovementBasic.glb
correspondence: auto
# no animation: the rest pose, for every column
frames: {start: 0, end: 11}
t: {keys: [[0, 0.0, linear], [11, 1.0]]}
voxel: {resolution: 128}      # charmix's part fields, and the baselines' whole-body fields
compare:
  methods: [charmix, sdf-lerp, levelset-morph, conv-wasserstein]   # row-major grid order
  layout: grid                # 2x2 (ceil(sqrt(methods)) columns); row: one row
  labels: true                # method name and t in each cell
  resolution: 48              # baseline lattice points per rest height (default 96, conv-wasserstein 64)
  sigma: 0.5                  # conv-wasserstein kernel, voxels: a wider one erodes thin limbs
  iterations: 40              # conv-wasserstein Sinkhorn iterations at most
# One camera for every cell (auto would frame each method's mesh on its own and hide size
# differences): both characters (1.5 and 2.2 tall) in view at three quarters.
camera: {position: [2.98, 1.3, 4.26], look_at: [0, 1.05, 0], fov: 32}
render: {width: 480, height: 270, spp: 4, material: clay}   # per cell; the baselines have no parts
