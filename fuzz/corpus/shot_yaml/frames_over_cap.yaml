version: 1
name: hostile
source: a.glb
target: b.glb
frames: {start: 0, end: 1000000}
