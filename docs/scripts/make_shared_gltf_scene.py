"""A product-shot glTF scene assembled from ../shared/data's models, exported by
Blender's own glTF exporter; it is large, so it stays out of the repository.

    python3 -m venv /tmp/bpyenv && /tmp/bpyenv/bin/pip install bpy==4.2.0
    /tmp/bpyenv/bin/python docs/scripts/make_shared_gltf_scene.py ../shared/data target/gltf/shared_scene.glb

Parts (Blender is Z-up; the exporter writes glTF's Y-up):
- "Bunny": bunny_cgal_37k.ply scaled to 1.0 across, turned 40 degrees, a glazed
  ceramic with a base-colour texture (a 256 x 256 gradient of stripes, projected from
  the side);
- "Teapot": teapot_utah_npm_3644v.obj, 0.9 across, polished copper (metallic 1);
- "Stand": a box the teapot stands on, dark wood with vertex colours;
- "Floor": a 6 x 6 plane, light grey;
- a camera framing them.
"""

import math
import sys

import bpy
from mathutils import Vector

data, out = sys.argv[-2], sys.argv[-1]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene


def material(name, color, metallic=0.0, roughness=0.5):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    bsdf = m.node_tree.nodes["Principled BSDF"]
    bsdf.inputs["Base Color"].default_value = (*color, 1.0)
    bsdf.inputs["Metallic"].default_value = metallic
    bsdf.inputs["Roughness"].default_value = roughness
    return m, bsdf


def fit(obj, size):
    """Scales obj to `size` across and stands it on z = 0, centred in x and y."""
    bpy.context.view_layer.update()
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    lo = Vector([min(c[i] for c in corners) for i in range(3)])
    hi = Vector([max(c[i] for c in corners) for i in range(3)])
    s = size / max(hi - lo)
    obj.scale = obj.scale * s
    bpy.context.view_layer.update()
    corners = [obj.matrix_world @ Vector(c) for c in obj.bound_box]
    lo = Vector([min(c[i] for c in corners) for i in range(3)])
    hi = Vector([max(c[i] for c in corners) for i in range(3)])
    obj.location -= Vector(((lo.x + hi.x) / 2, (lo.y + hi.y) / 2, lo.z))


bpy.ops.mesh.primitive_plane_add(size=6.0)
floor = bpy.context.object
floor.name = "Floor"
floor.data.materials.append(material("FloorGrey", (0.6, 0.6, 0.6), 0.0, 0.8)[0])

bpy.ops.wm.ply_import(filepath=f"{data}/models/bunny_cgal_37k.ply")
bunny = bpy.context.selected_objects[0]
bunny.name = "Bunny"
bunny.rotation_euler = (math.radians(90), 0, math.radians(40))
fit(bunny, 1.0)
bunny.location += Vector((-0.7, 0.0, 0.0))
img = bpy.data.images.new("stripes", 256, 256)
px = []
for y in range(256):
    for x in range(256):
        t = x / 255.0
        band = 1.0 if (y // 32) % 2 == 0 else 0.75
        px += [band * (0.9 - 0.5 * t), band * (0.5 + 0.3 * t), band * (0.2 + 0.6 * t), 1.0]
img.pixels = px
img.filepath_raw = "/tmp/viscut_stripes.png"
img.file_format = "PNG"
img.save()
glaze, bsdf = material("Glaze", (1, 1, 1), 0.0, 0.35)
tex = glaze.node_tree.nodes.new("ShaderNodeTexImage")
tex.image = img
glaze.node_tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
bunny.data.materials.append(glaze)
bpy.context.view_layer.objects.active = bunny
bpy.ops.object.mode_set(mode="EDIT")
bpy.ops.mesh.select_all(action="SELECT")
bpy.ops.uv.cube_project(cube_size=1.0)
bpy.ops.object.mode_set(mode="OBJECT")
bpy.ops.object.shade_smooth()

bpy.ops.mesh.primitive_cube_add(size=1.0)
stand = bpy.context.object
stand.name = "Stand"
stand.scale = (0.9, 0.9, 0.3)
stand.location = (0.8, 0.1, 0.15)
stand.rotation_euler = (0, 0, math.radians(-15))
wood, bsdf = material("Wood", (1, 1, 1), 0.0, 0.6)
attr = wood.node_tree.nodes.new("ShaderNodeVertexColor")
attr.layer_name = "Col"
wood.node_tree.links.new(attr.outputs["Color"], bsdf.inputs["Base Color"])
stand.data.materials.append(wood)
col = stand.data.color_attributes.new(name="Col", type="FLOAT_COLOR", domain="POINT")
for v in stand.data.vertices:
    t = v.co.x + 0.5
    col.data[v.index].color = (0.35 + 0.2 * t, 0.2 + 0.1 * t, 0.1, 1.0)

bpy.ops.wm.obj_import(filepath=f"{data}/models/teapot_utah_npm_3644v.obj")
teapot = bpy.context.selected_objects[0]
teapot.name = "Teapot"
teapot.rotation_euler = (math.radians(90), 0, math.radians(20))
fit(teapot, 0.9)
teapot.location += Vector((0.8, 0.1, 0.3))
teapot.data.materials.append(material("Copper", (0.95, 0.64, 0.54), 1.0, 0.3)[0])
bpy.context.view_layer.objects.active = teapot
bpy.ops.object.shade_smooth()

bpy.ops.object.camera_add(location=(2.6, -3.4, 1.9))
cam = bpy.context.object
cam.name = "Camera"
cam.data.lens_unit = "FOV"
cam.data.angle = math.radians(45)
cam.rotation_euler = (Vector((0.1, 0.0, 0.45)) - cam.location).to_track_quat("-Z", "Y").to_euler()
scene.camera = cam

bpy.ops.export_scene.gltf(
    filepath=out,
    export_format="GLB",
    export_cameras=True,
    export_yup=True,
    export_vertex_color="ACTIVE",
    export_materials="EXPORT",
)
print("wrote", out)
