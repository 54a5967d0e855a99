# blender -b --factory-startup --python-exit-code 1 --python scripts/blender-rig-check.py -- FILE.glb OUT.json
# Imports a glTF in headless Blender and writes the armatures' bones (name, parent,
# head in glTF's Y-up world) as JSON, so tests can compare what an animator would get.
import json
import sys

import bpy
import numpy

# Debian 12 pairs Blender 3.4's glTF importer with NumPy 1.24, which dropped the
# deprecated alias the importer still uses.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
src, out = args[0], args[1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
bones = []
for obj in bpy.data.objects:
    if obj.type != "ARMATURE":
        continue
    for b in obj.data.bones:
        h = obj.matrix_world @ b.head_local
        # Blender is Z-up: glTF (x, y, z) = Blender (x, z, -y).
        bones.append({"name": b.name, "parent": b.parent.name if b.parent else None,
                      "head": [h.x, h.z, -h.y]})
meshes = [o.name for o in bpy.data.objects if o.type == "MESH"]
with open(out, "w") as f:
    json.dump({"bones": bones, "meshes": meshes}, f)
