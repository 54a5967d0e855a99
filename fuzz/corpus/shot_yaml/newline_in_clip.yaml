version: 1
name: hostile
source: a.glb
target: b.glb
frames: {start: 0, end: 2}
animation: {clip: "source:#0\n  cmd = touch PWNED #"}
