# Imports a glTF file with Blender's own importer, headless, and prints what a
# user would see: one line "MACCHIA_BLENDER {json}" with the objects, the mesh
# objects, their triangles and the world position of every non-terrain object.
# Run: blender -b --factory-startup --python blender_import.py -- FILE.glb
import json
import sys

import numpy

# Debian 12's Blender 3.4 importer uses numpy.bool, which Debian's numpy 1.24
# removed (a packaging mismatch): give it back before the importer loads.
if "bool" not in numpy.__dict__:
    numpy.bool = bool

import bpy  # noqa: E402

path = sys.argv[sys.argv.index("--") + 1]
bpy.ops.wm.read_factory_settings(use_empty=True)
result = bpy.ops.import_scene.gltf(filepath=path)
objects = list(bpy.context.scene.objects)
triangles = 0
placed = []
for o in objects:
    if o.type != "MESH":
        continue
    o.data.calc_loop_triangles()
    triangles += len(o.data.loop_triangles)
    if not o.name.startswith("terrain"):
        w = o.matrix_world.translation
        placed.append([o.data.name, round(w.x, 3), round(w.y, 3), round(w.z, 3)])
print("MACCHIA_BLENDER " + json.dumps({
    "result": sorted(result),
    "objects": len(objects),
    "mesh_objects": sum(o.type == "MESH" for o in objects),
    "meshes": len(bpy.data.meshes),
    "triangles": triangles,
    "placed": placed,
}))
