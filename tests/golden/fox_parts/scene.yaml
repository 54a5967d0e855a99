# Golden case: the fox's labelled rest mesh (charmix-segment output, centimetres), each
# part in its palette colour, from a fixed pinhole camera.
version: 1
image: {width: 160, height: 90, spp: 64, seed: 3}
material: parts
camera: {mode: pinhole, position: [140, 85, 190], look_at: [0, 32, 0], fov: 30}
