version: 1
name: spin
source: a.glb
target: b.glb
animation: {clip: "target:Run", loop: false, fps: 24, root_motion: remove, hold_frame: 3}
frames: {start: 0, end: 11}
t: {keys: [[0, 0.25, smooth], [6, 0.5, step], [11, 1.0, linear]]}
voxel: {resolution: 64}
blend: {mode: rigid, voxel_size: 0.01}
camera: {turntable: 12, azimuth: 10, elevation: 20}
render: {width: 64, height: 36, spp: 1, material: clay, preview: true}
