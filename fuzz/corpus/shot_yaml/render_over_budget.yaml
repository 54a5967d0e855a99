version: 1
name: hostile
source: a.glb
target: b.glb
frames: {start: 0, end: 2}
render: {width: 16384, height: 16384, spp: 4096}
