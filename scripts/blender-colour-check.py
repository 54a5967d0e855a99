# blender -b --factory-startup --python-exit-code 1 --python scripts/blender-colour-check.py -- FILE.glb REST.ply
# The base colour of a character as Blender 3.4's glTF importer builds its materials,
# against charmix-segment's rest.ply vertex colours: for every rest.ply vertex, the
# Blender mesh corners (loops) at its position, each corner's base colour evaluated from
# the material's node tree (Principled BSDF / emission Base Color, through the
# importer's multiply mixes, image textures sampled at the corner's UV with the node's
# interpolation and extension, colour attributes, constant colours). A vertex passes when
# one of its corners is within 0.05 of it in every sRGB channel. Prints the share and
# exits 0; exits 1 when nothing could be matched.
import struct
import sys

import bpy
import numpy

if not hasattr(numpy, "bool"):
    numpy.bool = bool

args = sys.argv[sys.argv.index("--") + 1:]
src, ply = args[0], args[1]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=src)
for obj in bpy.data.objects:
    if obj.animation_data:
        obj.animation_data.action = None  # the stored node transforms: charmix's rest
bpy.context.scene.frame_set(0)
bpy.context.view_layer.update()
# The importer puts the stored node transforms either in the armature's rest or in its
# pose, depending on the file; the corners are collected under both (the pose as
# imported, then the armature's rest) and a rest vertex may match either.


def srgb_to_linear(c):
    c = numpy.clip(c, 0, 1)
    return numpy.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


def linear_to_srgb(c):
    c = numpy.clip(c, 0, 1)
    return numpy.where(c <= 0.0031308, c * 12.92, 1.055 * c ** (1 / 2.4) - 0.055)


images = {}


def image_array(img):
    if img.name not in images:
        w, h = img.size
        px = numpy.array(img.pixels[:], dtype=numpy.float64).reshape(h, w, img.channels)[:, :, :3]
        if img.colorspace_settings.name == "sRGB" and not img.is_float:
            px = srgb_to_linear(px)
        images[img.name] = px
    return images[img.name]


def sample(node, uv):
    px = image_array(node.image)
    h, w, _ = px.shape

    def wrap(i, n):
        if node.extension == "EXTEND":
            return min(max(i, 0), n - 1)
        if node.extension == "MIRROR":
            m = i % (2 * n)
            return m if m < n else 2 * n - 1 - m
        return i % n

    # Blender's rows run bottom to top, as its v does.
    x, y = uv[0] * w, uv[1] * h
    if node.interpolation == "Closest":
        return px[wrap(int(numpy.floor(y)), h), wrap(int(numpy.floor(x)), w)]
    x0, y0 = int(numpy.floor(x - 0.5)), int(numpy.floor(y - 0.5))
    fx, fy = x - 0.5 - x0, y - 0.5 - y0
    a = px[wrap(y0, h), wrap(x0, w)] * (1 - fx) + px[wrap(y0, h), wrap(x0 + 1, w)] * fx
    b = px[wrap(y0 + 1, h), wrap(x0, w)] * (1 - fx) + px[wrap(y0 + 1, h), wrap(x0 + 1, w)] * fx
    return a * (1 - fy) + b * fy


def evaluate(socket, mesh, loop):
    """Linear RGB a colour input has at a mesh corner."""
    if not socket.is_linked:
        v = socket.default_value
        return numpy.array([v[0], v[1], v[2]], dtype=numpy.float64) if hasattr(v, "__len__") else numpy.array([v, v, v])
    link = socket.links[0]
    node, out = link.from_node, link.from_socket
    if node.type == "TEX_IMAGE":
        uvs = mesh.uv_layers.active
        if node.inputs["Vector"].is_linked:
            uvnode = node.inputs["Vector"].links[0].from_node
            if uvnode.type == "UVMAP" and uvnode.uv_map in mesh.uv_layers:
                uvs = mesh.uv_layers[uvnode.uv_map]
        uv = uvs.data[loop].uv
        c = sample(node, (uv[0], uv[1]))
        return c if out.name == "Color" else numpy.ones(3)
    if node.type in ("MIX_RGB", "MIX"):
        blend = node.blend_type
        ins = [s for s in node.inputs if s.enabled]
        fac = evaluate(ins[0], mesh, loop)[0] if not ins[0].is_linked else evaluate(ins[0], mesh, loop)[0]
        a, b = evaluate(ins[1], mesh, loop), evaluate(ins[2], mesh, loop)
        if blend == "MULTIPLY":
            return a * (1 - fac) + a * b * fac
        return a * (1 - fac) + b * fac
    if node.type in ("VERTEX_COLOR", "ATTRIBUTE"):
        name = getattr(node, "layer_name", "") or getattr(node, "attribute_name", "")
        attrs = mesh.color_attributes
        attr = attrs.get(name) if name else attrs.active_color
        if attr is None and len(attrs):
            attr = attrs[0]
        if attr is None:
            return numpy.ones(3)
        if attr.domain == "CORNER":
            c = attr.data[loop].color
        else:
            c = attr.data[mesh.loops[loop].vertex_index].color
        return numpy.array(c[:3], dtype=numpy.float64)
    if node.type == "RGB":
        v = out.default_value
        return numpy.array(v[:3], dtype=numpy.float64)
    if node.type == "SEPARATE_COLOR" or node.type == "SEPRGB":
        return evaluate(node.inputs[0], mesh, loop)
    return evaluate(node.inputs[0], mesh, loop) if node.inputs else numpy.ones(3)


def base_socket(material):
    if material is None or not material.use_nodes:
        return None
    nodes = material.node_tree.nodes
    for n in nodes:
        if n.type == "BSDF_PRINCIPLED":
            return n.inputs["Base Color"]
    for n in nodes:  # unlit: the importer's emission / background colour
        if n.type in ("EMISSION", "BACKGROUND"):
            return n.inputs["Color"]
    return None


corners = []  # (glTF-space position, sRGB colour)


def collect():
    deps = bpy.context.evaluated_depsgraph_get()
    for obj in bpy.data.objects:
        if obj.type != "MESH":
            continue
        ev = obj.evaluated_get(deps)
        mesh = ev.to_mesh()
        for poly in mesh.polygons:
            mat = obj.material_slots[poly.material_index].material if obj.material_slots else None
            sock = base_socket(mat)
            for loop in poly.loop_indices:
                c = evaluate(sock, mesh, loop) if sock is not None else numpy.ones(3)
                p = ev.matrix_world @ mesh.vertices[mesh.loops[loop].vertex_index].co
                corners.append(((p.x, p.z, -p.y), linear_to_srgb(c)))
        ev.to_mesh_clear()


collect()
for obj in bpy.data.objects:
    if obj.type == "ARMATURE":
        for pb in obj.pose.bones:
            pb.matrix_basis.identity()
bpy.context.view_layer.update()
collect()

with open(ply, "rb") as f:
    data = f.read()
end = data.index(b"end_header\n") + len(b"end_header\n")
header = data[:end].decode()
nv = int([l for l in header.split("\n") if l.startswith("element vertex")][0].split()[2])
stride = 12 + 3 + 4
verts = []
for i in range(nv):
    o = end + i * stride
    x, y, z = struct.unpack_from("<fff", data, o)
    r, g, b = data[o + 12:o + 15]
    verts.append(((x, y, z), numpy.array([r, g, b]) / 255.0))

import mathutils

tree = mathutils.kdtree.KDTree(len(corners))
for i, (p, _) in enumerate(corners):
    tree.insert(p, i)
tree.balance()
ext = numpy.ptp(numpy.array([v[0] for v in verts]), axis=0).max()
matched = good = 0
for p, c in verts:
    near = tree.find_range(p, 1e-4 * ext)
    if not near:
        continue
    matched += 1
    if any(numpy.all(numpy.abs(corners[i][1] - c) <= 0.05) for _, i, _ in near):
        good += 1
print("colour check: %s: %d of %d rest vertices matched a Blender corner, %d (%.3f) within 0.05"
      % (src, matched, nv, good, good / max(matched, 1)))
sys.exit(0 if matched else 1)
