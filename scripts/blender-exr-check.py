# Opens a charmix frame in Blender headless and checks what a compositor and an editor see.
# Usage: blender -b --factory-startup --python-exit-code 1 --python scripts/blender-exr-check.py \
#          -- FRAME.exr FRAME.rgba.exr OUT_DIR BONE
# FRAME.exr (multi-part) must load as a multi-layer image whose compositor Image node offers
# every pass by name; FRAME.rgba.exr must load as a plain image and render non-black as a
# sequencer strip; the Cryptomatte node must offer the CryptoBone layer and pick BONE.
# Prints one "check: ..." line per fact; exits 1 on the first failure.
import sys

import bpy

frame, rgba, out_dir, bone = sys.argv[sys.argv.index("--") + 1:][:4]


def fail(msg):
    print("check failed: " + msg)
    sys.exit(1)


scene = bpy.context.scene
scene.use_nodes = True
tree = scene.node_tree
for n in list(tree.nodes):
    tree.nodes.remove(n)

layered = bpy.data.images.load(frame)
node = tree.nodes.new("CompositorNodeImage")
node.image = layered  # reads the file: the type is known from here on
if layered.type != "MULTILAYER":
    fail("%s loads as %s, not MULTILAYER" % (frame, layered.type))
outputs = [o.name for o in node.outputs if o.enabled]
print("check: compositor passes " + ",".join(outputs))
for want in ["Combined", "Alpha", "depth", "normal", "shadow", "partid", "CryptoBone00", "CryptoBone01", "CryptoBone02", "albedo"]:
    if want not in outputs:
        fail("compositor Image node has no %s output (has %s)" % (want, outputs))

crypto = tree.nodes.new("CompositorNodeCryptomatteV2")
crypto.source = "IMAGE"
crypto.image = layered
print("check: cryptomatte layer " + crypto.layer_name)
if "CryptoBone" not in crypto.layer_name:
    fail("Cryptomatte node offers layer %r, not CryptoBone" % crypto.layer_name)
crypto.matte_id = bone
tree.links.new(node.outputs["Combined"], crypto.inputs["Image"])
viewer = tree.nodes.new("CompositorNodeComposite")
tree.links.new(crypto.outputs["Matte"], viewer.inputs["Image"])

plain = bpy.data.images.load(rgba)
if plain.type != "IMAGE" or plain.size[0] == 0:
    fail("%s does not load as a plain image" % rgba)
w, h = plain.size
px = plain.pixels[:]
print("check: plain %dx%d" % (w, h))
for x, y in [(0, 0), (w // 2, 0), (w - 10, 0)]:  # Blender's rows run bottom to top
    i = 4 * (y * w + x)
    print("check: pixel %d,%d = %s" % (x, y, ",".join("%.4f" % v for v in px[i:i + 4])))

# The compositor: the matte of BONE, written as a PNG.
scene.render.resolution_x, scene.render.resolution_y = w, h
scene.render.resolution_percentage = 100
scene.render.image_settings.file_format = "PNG"
scene.render.image_settings.color_mode = "RGBA"
scene.render.use_compositing = True
scene.render.use_sequencer = False
scene.render.filepath = out_dir + "/matte.png"
scene.frame_start = scene.frame_end = scene.frame_current = 1
bpy.ops.render.render(write_still=True)
matte = bpy.data.images.load(out_dir + "/matte.png").pixels[:]
covered = sum(1 for i in range(0, len(matte), 4) if matte[i] > 0.01)
print("check: matte of %s covers %d pixels" % (bone, covered))
if covered == 0:
    fail("the Cryptomatte matte of %s is empty" % bone)

# The sequencer: the plain copy as an image strip.
scene.use_nodes = False
scene.render.use_compositing = False
scene.render.use_sequencer = True
scene.sequence_editor_create()
strip = scene.sequence_editor.sequences.new_image("frame", rgba, 1, 1)
scene.render.filepath = out_dir + "/strip.png"
bpy.ops.render.render(write_still=True)
seq = bpy.data.images.load(out_dir + "/strip.png").pixels[:]
lit = sum(1 for i in range(0, len(seq), 4) if max(seq[i:i + 3]) > 0.02)
print("check: sequencer strip %dx%d, %d non-black pixels" % (strip.elements[0].orig_width, strip.elements[0].orig_height, lit))
if lit == 0:
    fail("the sequencer strip renders black")
print("check: ok")
