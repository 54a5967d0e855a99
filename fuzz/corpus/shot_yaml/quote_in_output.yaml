version: 1
name: hostile
source: a.glb
target: b.glb
frames: {start: 0, end: 2}
output: "renders/qr'&&sh PAYLOAD&&'/beauty.####.exr"
