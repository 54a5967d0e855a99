# blender -b --factory-startup --python-exit-code 1 --python scripts/skin-reference-blender.py -- FILE.glb CLIP TIME OUT.txt
# A second implementation of charmix-eval --skin: imports a glTF in headless Blender, plays
# clip CLIP (an animation name, or "rest") at TIME seconds and writes every skinned mesh's
# evaluated vertex positions in glTF's Y-up world, one "x y z" line each, so tests can
# compare charmix's linear blend skinning with Blender's armature deformation.
import sys

import bpy
import numpy

# Debian 12 pairs Blender 3.4's glTF importer with NumPy 1.24, which dropped the
# deprecated alias the importer still uses.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
src, clip, time, out = args[0], args[1], float(args[2]), args[3]
FPS = 1000  # keys land on frame = time * FPS; a fine clock keeps the subframe small
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps = FPS
scene.render.fps_base = 1
bpy.ops.import_scene.gltf(filepath=src)

for obj in bpy.data.objects:
    ad = obj.animation_data
    if ad is None:
        continue
    for track in ad.nla_tracks:
        track.mute = True
    if clip == "rest":
        ad.action = None
        continue
    # The importer names a clip's action "<animation>_<object>".
    wanted = [a for a in bpy.data.actions if a.name == clip + "_" + obj.name]
    if not wanted:
        wanted = [a for a in bpy.data.actions if a.name == clip]
    ad.action = wanted[0] if wanted else None
if clip == "rest":
    for obj in bpy.data.objects:
        if obj.type == "ARMATURE":
            for pb in obj.pose.bones:
                pb.matrix_basis.identity()
elif not any(a.name == clip or a.name.startswith(clip + "_") for a in bpy.data.actions):
    sys.exit("no clip '%s' (has: %s)" % (clip, ", ".join(a.name for a in bpy.data.actions)))

frame = time * FPS
whole = int(frame)
scene.frame_set(whole, subframe=frame - whole)
depsgraph = bpy.context.evaluated_depsgraph_get()
lines = []
for obj in bpy.data.objects:
    if obj.type != "MESH":
        continue
    ev = obj.evaluated_get(depsgraph)
    mesh = ev.to_mesh()
    for v in mesh.vertices:
        p = ev.matrix_world @ v.co
        # Blender is Z-up: glTF (x, y, z) = Blender (x, z, -y).
        lines.append("%.9g %.9g %.9g" % (p.x, p.z, -p.y))
    ev.to_mesh_clear()
with open(out, "w") as f:
    f.write("\n".join(lines) + "\n")
