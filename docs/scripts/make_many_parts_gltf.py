"""Ten parts (spheres and boxes turned at random, seed 3, random materials) exported by
Blender's glTF exporter, for docs/BENCHMARKS.md §20:

    /tmp/bpyenv/bin/python docs/scripts/make_many_parts_gltf.py target/gltf/parts10.glb
"""
import bpy, math, random, sys
random.seed(3)
bpy.ops.wm.read_factory_settings(use_empty=True)
for i in range(10):
    x, y = (i % 5) * 0.7 - 1.4, (i // 5) * 0.8 - 0.4
    if i % 2:
        bpy.ops.mesh.primitive_cube_add(size=0.35, location=(x, y, 0.175))
    else:
        bpy.ops.mesh.primitive_uv_sphere_add(segments=24, ring_count=12, radius=0.2, location=(x, y, 0.2))
        bpy.ops.object.shade_smooth()
    o = bpy.context.object
    o.name = f"Part{i}"
    o.rotation_euler = (0, 0, math.radians(random.uniform(0, 90)))
    m = bpy.data.materials.new(f"M{i}"); m.use_nodes = True
    b = m.node_tree.nodes["Principled BSDF"]
    b.inputs["Base Color"].default_value = (random.random(), random.random(), random.random(), 1)
    b.inputs["Metallic"].default_value = 0.0 if i % 3 else 1.0
    b.inputs["Roughness"].default_value = random.uniform(0.3, 0.9)
    o.data.materials.append(m)
bpy.ops.export_scene.gltf(filepath=sys.argv[-1], export_format="GLB")
