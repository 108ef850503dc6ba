# Blender (background) imports DIR/rest.obj, plays DIR/motion.pc2 through a Mesh Cache modifier,
# and compares the evaluated vertices with DIR/frames.npy at a few frames (1e-4 in the mesh's units).
#   blender --background --factory-startup --python-exit-code 1 --python tests/blender/check_pc2.py -- DIR
# Exit 0 when every checked frame matches, 1 with the first mismatch printed otherwise.
import struct
import sys

import bpy

out = sys.argv[sys.argv.index("--") + 1]
npy = open(out + "/frames.npy", "rb").read()
header_len = struct.unpack("<H", npy[8:10])[0]
header = npy[10:10 + header_len].decode("latin1")
shape = tuple(int(s) for s in header.split("'shape': (")[1].split(")")[0].split(",") if s.strip())
frames, vertices = shape[0], shape[1]
data = npy[10 + header_len:]

def truth(t, v):
    return struct.unpack_from("<3f", data, ((t * vertices) + v) * 12)

bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.wm.obj_import(filepath=out + "/rest.obj", forward_axis="Y", up_axis="Z")  # no axis change
obj = bpy.context.selected_objects[0]
if len(obj.data.vertices) != vertices:
    print(f"check_pc2: Blender imported {len(obj.data.vertices)} vertices, frames.npy has {vertices}")
    sys.exit(1)
mod = obj.modifiers.new("cache", "MESH_CACHE")
mod.cache_format = "PC2"
mod.filepath = out + "/motion.pc2"
mod.frame_start = 0
worst = 0.0
for t in sorted({0, frames // 3, frames // 2, frames - 1}):
    bpy.context.scene.frame_set(t)
    mesh = obj.evaluated_get(bpy.context.evaluated_depsgraph_get()).to_mesh()
    for v in range(vertices):
        got, want = mesh.vertices[v].co, truth(t, v)
        err = max(abs(got[i] - want[i]) for i in range(3))
        worst = max(worst, err)
        if err > 1e-4:
            print(f"check_pc2: frame {t} vertex {v}: Blender {tuple(got)}, frames.npy {want}")
            sys.exit(1)
print(f"check_pc2: {frames} frames, {vertices} vertices; frames checked match frames.npy within {worst:.2e}")
sys.exit(0)
