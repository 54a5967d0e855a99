# Golden case: a level-set sphere (made by the test with createLevelSetSphere, r = 1 at
# (0, 1, 0)) in clay, framed automatically, on the shadow-catching ground.
version: 1
image: {width: 160, height: 90, spp: 64, seed: 7}
material: clay
camera: {mode: auto, azimuth: 20, elevation: 15, fov: 30, margin: 1.3}
