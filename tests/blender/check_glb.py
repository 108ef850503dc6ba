# Imports a .glb (model/glb_frame_sink.hpp) in Blender and compares its animation with frames.npy:
#   blender -b --factory-startup --python scripts/blender_check_glb.py -- FILE.glb FRAMES.npy FPS [FRAME ...]
# At each frame (default: first, middle, last) the visible object's evaluated vertices (shape keys
# applied, Blender's Z up turned back to glTF's Y up) must match frames.npy within 1e-4 units.
# Prints "blender_check_glb: ok ..." and exits 0, or names the frame and the error and exits 1.
import ast
import struct
import sys

import bpy


def read_frames(path):  # float32 [T, V, 3] .npy (NpyFrameSink) -> T, V, flat list of values; no numpy here
    with open(path, "rb") as f:
        data = f.read()
    if data[:6] != b"\x93NUMPY":
        sys.exit(f"blender_check_glb: {path} is not a .npy file")
    n = struct.unpack_from("<H", data, 8)[0] if data[6] == 1 else struct.unpack_from("<I", data, 8)[0]
    at = 10 if data[6] == 1 else 12
    header = ast.literal_eval(data[at:at + n].decode("latin1"))
    if header["descr"] != "<f4" or header["fortran_order"] or len(header["shape"]) != 3 or header["shape"][2] != 3:
        sys.exit(f"blender_check_glb: {path}: expected float32 [T, V, 3], got {header}")
    T, V, _ = header["shape"]
    return T, V, struct.unpack_from(f"<{T * V * 3}f", data, at + n)


args = sys.argv[sys.argv.index("--") + 1:]
glb, npy, fps = args[0], args[1], float(args[2])
T, V, values = read_frames(npy)
check = [int(a) for a in args[3:]] or sorted({0, T // 2, T - 1})
try:  # Debian's Blender 3.4 glTF importer uses np.bool, which NumPy 1.24 removed
    import numpy
    if "bool" not in numpy.__dict__:
        numpy.bool = bool
except ImportError:
    sys.exit("blender_check_glb: Blender's glTF importer needs NumPy (apt-get install python3-numpy)")
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps, scene.render.fps_base = int(round(fps)), round(fps) / fps
bpy.ops.import_scene.gltf(filepath=glb)
meshes = [o for o in scene.objects if o.type == "MESH"]
worst = 0.0
for f in check:
    scene.frame_set(f)  # the importer puts glTF time t / fps on Blender frame t
    dg = bpy.context.evaluated_depsgraph_get()
    shown = [o for o in meshes if min(o.evaluated_get(dg).matrix_world.to_scale()) > 0.5]
    if len(shown) != 1:
        print(f"blender_check_glb: frame {f}: {len(shown)} objects shown, expected 1"); sys.exit(1)
    ev = shown[0].evaluated_get(dg)
    me = ev.to_mesh()
    X = [ev.matrix_world @ v.co for v in me.vertices]
    ev.to_mesh_clear()
    if len(X) != V:
        print(f"blender_check_glb: frame {f}: {len(X)} vertices, frames.npy has {V}"); sys.exit(1)
    base = f * V * 3
    err = 0.0
    for i, p in enumerate(X):  # Blender (x, -z, y) back to glTF (x, y, z)
        want = values[base + 3 * i:base + 3 * i + 3]
        err = max(err, abs(p.x - want[0]), abs(p.z - want[1]), abs(-p.y - want[2]))
    worst = max(worst, err)
    if err > 1e-4:
        print(f"blender_check_glb: frame {f}: max vertex error {err:.3g} (limit 1e-4)"); sys.exit(1)
print(f"blender_check_glb: ok, {len(meshes)} objects, {T} frames, frames {check} within {worst:.2g}")
