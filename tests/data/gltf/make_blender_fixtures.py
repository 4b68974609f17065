# Makes the Blender fixtures of tests/data/gltf with Blender's own glTF exporter (io_scene_gltf2):
#   blender -b --factory-startup --python tests/data/gltf/make_blender_fixtures.py -- tests/data/gltf
# Writes blender_armature.glb (a 4-bone armature, no mesh, 24 frames at 24 fps: bones bending,
# the root travelling) and blender_skinned.glb (the same armature skinning a box mesh of 4 parts,
# one material), both sampled by the exporter at every frame.
import math
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1] if "--" in sys.argv else "."


def reset():
    bpy.ops.wm.read_factory_settings(use_empty=True)
    scene = bpy.context.scene
    scene.render.fps = 24
    scene.frame_start = 1
    scene.frame_end = 24
    return scene


def armature():
    data = bpy.data.armatures.new("Rig")
    rig = bpy.data.objects.new("Rig", data)
    bpy.context.scene.collection.objects.link(rig)
    bpy.context.view_layer.objects.active = rig
    bpy.ops.object.mode_set(mode="EDIT")
    heads = [(0, 0, 1.0), (0, 0, 1.3), (0, 0, 1.6), (0, 0, 1.8)]
    tails = [(0, 0, 1.3), (0, 0, 1.6), (0, 0, 1.8), (0, 0, 2.0)]
    names = ["pelvis", "spine", "neck", "head"]
    parent = None
    for n, h, t in zip(names, heads, tails):
        b = data.edit_bones.new(n)
        b.head, b.tail = h, t
        if parent:
            b.parent = parent
            b.use_connect = True
        parent = b
    bpy.ops.object.mode_set(mode="POSE")
    for f in range(1, 25):
        a = 2 * math.pi * (f - 1) / 24
        pelvis = rig.pose.bones["pelvis"]
        pelvis.location = (0.3 * math.sin(a), 0, 0.1 * (f - 1) / 23)
        pelvis.keyframe_insert("location", frame=f)
        for i, n in enumerate(["spine", "neck", "head"]):
            pb = rig.pose.bones[n]
            pb.rotation_mode = "XYZ"
            pb.rotation_euler = (0.4 * math.sin(a + i), 0.3 * math.cos(a), 0.2 * i * math.sin(2 * a))
            pb.keyframe_insert("rotation_euler", frame=f)
    bpy.ops.object.mode_set(mode="OBJECT")
    return rig


def skinned_box(rig):
    mesh = bpy.data.meshes.new("Body")
    verts, faces = [], []
    groups = {"pelvis": (1.0, 1.3), "spine": (1.3, 1.6), "neck": (1.6, 1.8), "head": (1.8, 2.0)}
    for name, (z0, z1) in groups.items():
        base = len(verts)
        for z in (z0, z1):
            for x, y in ((-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1)):
                verts.append((x, y, z))
        faces += [(base + 0, base + 3, base + 2, base + 1), (base + 4, base + 5, base + 6, base + 7)]
        for k in range(4):
            a, b = base + k, base + (k + 1) % 4
            faces.append((a, b, b + 4, a + 4))
    mesh.from_pydata(verts, [], faces)
    body = bpy.data.objects.new("Body", mesh)
    bpy.context.scene.collection.objects.link(body)
    for i, name in enumerate(groups):
        g = body.vertex_groups.new(name=name)
        g.add(list(range(8 * i, 8 * i + 8)), 1.0, "REPLACE")
    body.parent = rig
    mod = body.modifiers.new("Armature", "ARMATURE")
    mod.object = rig
    mat = bpy.data.materials.new("Skin")
    mat.use_nodes = True
    mat.node_tree.nodes["Principled BSDF"].inputs["Base Color"].default_value = (0.8, 0.5, 0.4, 1)
    mesh.materials.append(mat)
    return body


def export(path):
    bpy.ops.export_scene.gltf(filepath=path, export_format="GLB", export_animations=True,
                              export_force_sampling=True, export_frame_range=True,
                              export_current_frame=False, export_apply=False)


reset()
armature()
export(out + "/blender_armature.glb")
reset()
skinned_box(armature())
export(out + "/blender_skinned.glb")
