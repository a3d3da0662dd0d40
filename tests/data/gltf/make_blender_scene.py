"""Builds the multi-part glTF test scene with Blender's own glTF exporter.

    python3 -m venv /tmp/bpyenv && /tmp/bpyenv/bin/pip install bpy==4.2.0
    /tmp/bpyenv/bin/python tests/data/gltf/make_blender_scene.py tests/data/gltf/blender_parts.glb

The scene (Blender is Z-up; its exporter writes glTF's Y-up):
- "Floor": a 4 x 4 plane, grey (the floor-like part viscut turns into its ground);
- "Pedestal": a box turned 30 degrees about the vertical, a brushed metal;
- "Ball": a UV sphere on the pedestal with a 64 x 64 checker base-colour texture;
- "Vase": a cylinder with vertex colours (a red-to-blue gradient, COLOR_0), scaled;
- "Knob" and "Knob.001": two nodes sharing one mesh (linked duplicates);
- "Camera": a perspective camera looking at the pedestal.
"""

import math
import sys

import bpy
from mathutils import Vector

out = sys.argv[-1]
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


def named(obj, name, mat):
    obj.name = name
    obj.data.name = name + "Mesh"
    obj.data.materials.append(mat)
    return obj


# Floor.
bpy.ops.mesh.primitive_plane_add(size=4.0, location=(0, 0, 0))
named(bpy.context.object, "Floor", material("FloorGrey", (0.5, 0.5, 0.5), 0.0, 0.9)[0])

# Pedestal: 0.8 x 0.8 x 0.5, turned 30 degrees.
bpy.ops.mesh.primitive_cube_add(size=1.0, location=(0, 0, 0.25))
ped = named(bpy.context.object, "Pedestal", material("BrushedMetal", (0.8, 0.75, 0.7), 1.0, 0.35)[0])
ped.scale = (0.8, 0.8, 0.5)
ped.rotation_euler = (0, 0, math.radians(30))

# Ball with a checker texture.
img = bpy.data.images.new("checker", 64, 64)
px = []
for y in range(64):
    for x in range(64):
        on = ((x // 8) + (y // 8)) % 2 == 0
        px += [0.9, 0.6, 0.1, 1.0] if on else [0.1, 0.3, 0.8, 1.0]
img.pixels = px
img.filepath_raw = "/tmp/viscut_checker.png"
img.file_format = "PNG"
img.save()
ball_mat, bsdf = material("Checker", (1.0, 1.0, 1.0), 0.0, 0.4)
tex = ball_mat.node_tree.nodes.new("ShaderNodeTexImage")
tex.image = img
ball_mat.node_tree.links.new(tex.outputs["Color"], bsdf.inputs["Base Color"])
bpy.ops.mesh.primitive_uv_sphere_add(segments=32, ring_count=16, radius=0.3, location=(0, 0, 0.8))
named(bpy.context.object, "Ball", ball_mat)
bpy.ops.object.shade_smooth()

# Vase with vertex colours, scaled in z.
vase_mat, bsdf = material("VaseGlaze", (1.0, 1.0, 1.0), 0.0, 0.3)
attr_node = vase_mat.node_tree.nodes.new("ShaderNodeVertexColor")
attr_node.layer_name = "Col"
vase_mat.node_tree.links.new(attr_node.outputs["Color"], bsdf.inputs["Base Color"])
bpy.ops.mesh.primitive_cylinder_add(vertices=24, radius=0.2, depth=1.0, location=(1.1, 0.4, 0.4))
vase = named(bpy.context.object, "Vase", vase_mat)
vase.scale = (1.0, 1.0, 0.8)
col = vase.data.color_attributes.new(name="Col", type="FLOAT_COLOR", domain="POINT")
for v in vase.data.vertices:
    t = (v.co.z + 0.5)
    col.data[v.index].color = (1.0 - t, 0.2, t, 1.0)
bpy.ops.object.shade_smooth()

# Two knobs sharing one mesh.
bpy.ops.mesh.primitive_ico_sphere_add(subdivisions=2, radius=0.12, location=(-1.0, -0.6, 0.12))
knob = named(bpy.context.object, "Knob", material("Rubber", (0.05, 0.05, 0.05), 0.0, 0.8)[0])
bpy.ops.object.shade_smooth()
knob2 = knob.copy()
knob2.location = (-1.0, 0.6, 0.12)
scene.collection.objects.link(knob2)

# Camera.
bpy.ops.object.camera_add(location=(3.2, -3.6, 2.4))
cam = bpy.context.object
cam.name = "Camera"
cam.data.lens_unit = "FOV"
cam.data.angle = math.radians(40)
cam.rotation_euler = (Vector((0, 0, 0.4)) - cam.location).to_track_quat("-Z", "Y").to_euler()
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
