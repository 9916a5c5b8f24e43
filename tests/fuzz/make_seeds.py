#!/usr/bin/python3
"""Writes the fuzz targets' seed corpora (tests/fuzz/NAME/seeds) from the project's test data.

  make_seeds.py GRASPSCOPE_BINARY

The seeds are small valid inputs of every kind each reader takes: arrays numpy writes, the files
graspscope itself writes (a tiny session run, sample, score, bins), the meshes of assets/meshes,
the test suite's ONNX models (tests/sessions/make_quality_model.py). Targets whose first input
byte picks a file name (extension) get that byte prepended. Deterministic; run it again after a
file format changes, and commit the result.
"""

import io
import json
import os
import shutil
import struct
import subprocess
import sys
import tempfile
import zlib

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
MESHES = os.path.join(ROOT, "assets", "meshes")


def put(target, name, data, selector=None):
    folder = os.path.join(HERE, target, "seeds")
    os.makedirs(folder, exist_ok=True)
    if isinstance(data, str):
        data = data.encode()
    if selector is not None:
        data = bytes([selector]) + data
    with open(os.path.join(folder, name), "wb") as f:
        f.write(data)


def npy_bytes(array, **kwargs):
    buffer = io.BytesIO()
    np.save(buffer, array, **kwargs)
    return buffer.getvalue()


def png_bytes(width, height, rows, bit_depth=16):
    def chunk(kind, payload):
        body = kind + payload
        return struct.pack(">I", len(payload)) + body + struct.pack(">I", zlib.crc32(body))
    raw = b"".join(b"\0" + row for row in rows)
    return (b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, bit_depth, 0, 0, 0, 0))
            + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b""))


def read(path):
    with open(path, "rb") as f:
        return f.read()


def run(binary, *args):
    subprocess.run([binary, *args], check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def main():
    binary = os.path.abspath(sys.argv[1])
    for target in os.listdir(HERE):
        seeds = os.path.join(HERE, target, "seeds")
        if os.path.isdir(seeds):
            shutil.rmtree(seeds)
    work = tempfile.mkdtemp()
    try:
        make(binary, work)
    finally:
        shutil.rmtree(work)


def make(binary, work):
    # npy: dtypes, byte orders, Fortran order, versions.
    put("npy", "f4.npy", npy_bytes(np.arange(6, dtype="<f4")))
    put("npy", "f8_2d.npy", npy_bytes(np.linspace(0, 1, 6).reshape(2, 3)))
    put("npy", "u2_big.npy", npy_bytes(np.arange(4, dtype=">u2")))
    put("npy", "fortran.npy", npy_bytes(np.asfortranarray(np.arange(6.0).reshape(3, 2))))
    put("npy", "bool.npy", npy_bytes(np.array([True, False, True])))
    put("npy", "i8_scalar.npy", npy_bytes(np.int64(7)))
    put("npy", "f2.npy", npy_bytes(np.array([0.5, -2, np.inf], dtype="<f2")))
    buffer = io.BytesIO()
    np.lib.format.write_array(buffer, np.arange(3, dtype="<i4"), version=(2, 0))
    put("npy", "v2.npy", buffer.getvalue())

    # npz: deflated and stored, several members, empty.
    for name, save in (("compressed.npz", np.savez_compressed), ("stored.npz", np.savez)):
        buffer = io.BytesIO()
        save(buffer, q=np.linspace(0, 1, 5), labels=np.arange(5, dtype=np.int32))
        put("npz", name, buffer.getvalue())
    buffer = io.BytesIO()
    np.savez(buffer)
    put("npz", "empty.npz", buffer.getvalue())

    # numeric CSV / TXT (first byte: 0 .csv, 1 .txt, 2 .CSV, 3 no extension; bit 4: key "1").
    put("numeric_file", "header.csv", "a,b\n0.5,1\n2,nan\n-inf,3e-4\n", 0)
    put("numeric_file", "quoted.csv", '"id", "p"\n"0", "0.25"\n1,0.75\n', 4)
    put("numeric_file", "hash_header.csv", "# x,y\n1,2\n3,4\n", 0)
    put("numeric_file", "columns.txt", "# comment\n1 2 3\n4 5 6\n", 5)
    put("numeric_file", "single.txt", "0.001\n0.002\n", 3)

    # Files graspscope writes: a tiny session, sample, score, bins.
    session_dir = os.path.join(work, "tiny")
    os.makedirs(os.path.join(session_dir, "meshes"))
    shutil.copy(os.path.join(MESHES, "box.obj"), os.path.join(session_dir, "meshes"))
    session = (
        "seed: 3\nscene:\n  objects:\n    - {name: box, mesh: meshes/box.obj}\n"
        "  camera: {height: 0.5, image_width: 48, image_height: 40, fx: 60, fy: 60, cx: 23.5, "
        "cy: 19.5}\nsampler: {min_distance_from_border: 4, downsample: 1}\n"
        "scorer:\n  analytic: {samples: 2}\ncem: {seeds: 8, samples: 6, iterations: 1}\n"
        "grasp_function: {step: 8, angles: 2}\n")
    with open(os.path.join(session_dir, "session.yaml"), "w") as f:
        f.write(session)
    out = os.path.join(session_dir, "out")
    run(binary, "run", os.path.join(session_dir, "session.yaml"), "--out", out)
    put("session_yaml", "tiny.yaml", session)
    put("session_yaml", "demo.yaml", read(os.path.join(ROOT, "assets", "sessions", "demo.yaml")))
    defaults = subprocess.run([binary, "session", "--defaults"], check=True,
                              stdout=subprocess.PIPE).stdout
    put("session_yaml", "defaults.yaml", defaults)
    put("results_json", "results.json", read(os.path.join(out, "results.json")))
    companions = os.path.join(HERE, "results_json", "companions")
    shutil.rmtree(companions, ignore_errors=True)
    os.makedirs(companions)
    for name in ("depth.npy", "color.png", "sampler_edges.npy", "grasp_function_raw.npy",
                 "grasp_function_smoothed.npy", "grasp_function_angle.npy"):
        shutil.copy(os.path.join(out, name), companions)

    make_serve_requests(binary, out)

    sample = os.path.join(work, "sample")
    run(binary, "sample", os.path.join(MESHES, "box.obj"), "--out", sample, "--grasps", "5",
        "--seed", "1")
    put("grasps_json", "grasps.json", read(os.path.join(sample, "grasps.json")))
    put("scene_yaml", "scene.yaml", read(os.path.join(sample, "scene.yaml")))
    put("intrinsics", "camera.intr", read(os.path.join(sample, "camera.intr")))
    put("intrinsics", "skew.intr", '{"_fx": 525, "_fy": 520, "_cx": 319.5, "_cy": 239.5, '
        '"_skew": 0.5, "_width": 640, "_height": 480, "_frame": "primesense"}')
    put("transform", "camera.tf", read(os.path.join(sample, "camera.tf")))
    for name, extra in (("box", []), ("sphere_as_modelled", ["--as-modelled"])):
        rendered = os.path.join(work, "render_" + name)
        mesh = "box.obj" if name == "box" else "sphere.ply"
        run(binary, "render", os.path.join(MESHES, mesh), "--formats", "scene", "--out", rendered,
            *extra)
        put("scene_json", name + ".json", read(os.path.join(rendered, "scene.json")))
    score = os.path.join(work, "score")
    run(binary, "score", os.path.join(sample, "grasps.json"), "--scene",
        os.path.join(sample, "scene.yaml"), "--out", score)
    put("qualities_json", "qualities.json", read(os.path.join(score, "qualities.json")))
    metric = os.path.join(work, "metric.txt")
    with open(metric, "w") as f:
        f.write("0\n0.0004\n0.0011\n0.0016\n0.0025\n0.003\n0.0001\n0.002\n")
    bins = subprocess.run([binary, "bins", metric, "--classes", "4", "--method", "percentile",
                           "--json"], check=True, stdout=subprocess.PIPE).stdout
    put("bins_json", "bins.json", bins)

    # Predictions (first byte: 0 .csv, 1 .npy; bit 2: logits) for grasp ids 0, 1, 2.
    put("predictions", "probabilities.csv", "id,p0,p1\n2,0.5,0.5\n0,0.1,0.9\n1,1,0\n", 0)
    put("predictions", "logits.csv", "id,a,b,c\n0,1,2,3\n1,-1,0,1\n2,0,0,0\n", 2)
    put("predictions", "binary.npy", npy_bytes(np.array([0.2, 0.7, 0.9])), 1)
    put("predictions", "rows.npy", npy_bytes(np.full((3, 6), 1 / 6)), 1)
    # Class predictions against truth 0 1 2 1 (first byte: 0 .csv, 1 .npy, 2 .txt).
    put("class_predictions", "ids.txt", "0\n2\n2\n1\n", 2)
    put("class_predictions", "probabilities.csv", "p0,p1,p2\n0.8,0.1,0.1\n0,1,0\n0.2,0.2,0.6\n"
        "0.3,0.4,0.3\n", 0)
    put("class_predictions", "logits.npy", npy_bytes(np.arange(12.0).reshape(4, 3)), 1)

    # Depth images of an 8 x 6 camera (first byte: 0 .npy, 1 .png).
    depth = np.full((6, 8), 0.7, dtype=np.float32)
    depth[2, 3] = 0
    depth[4, 5] = np.nan
    put("depth_image", "depth.npy", npy_bytes(depth), 0)
    put("depth_image", "depth_u2.npy", npy_bytes(np.full((6, 8, 1), 700, dtype=np.uint16)), 0)
    put("depth_image", "mask.npy", npy_bytes(np.eye(6, 8, dtype=bool)), 0)
    put("depth_image", "mask.png", png_bytes(8, 6, [struct.pack(">8H", *range(8))] * 6), 1)
    put("depth_image", "mask8.png", png_bytes(8, 6, [bytes(range(8))] * 6, bit_depth=8), 1)

    # Meshes (first byte: 0 .ply, 1 .off, 2 .stl, 3 .obj, 4 .gltf, 5 .glb, 6 .dae; the header
    # checks take the first four).
    meshes = [("cylinder.ply", 0), ("sphere.ply", 0), ("l_shape.off", 1), ("sphere.off", 1),
              ("box.stl", 2), ("cylinder.stl", 2), ("box.obj", 3), ("plate.obj", 3),
              ("l_shape.glb", 5), ("mug.dae", 6)]
    for name, selector in meshes:
        put("mesh_load", name, read(os.path.join(MESHES, name)), selector)
        if selector < 4:
            put("mesh_header", name, read(os.path.join(MESHES, name)), selector)
    box = [(0, 0, 0), (0.05, 0, 0), (0, 0.05, 0), (0, 0, 0.05)]
    faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
    header = ("ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\n"
              "property float y\nproperty float z\nelement face 4\n"
              "property list uchar int vertex_indices\nend_header\n").encode()
    binary_ply = header + b"".join(struct.pack("<3f", *v) for v in box) + b"".join(
        struct.pack("<B3i", 3, *f) for f in faces)
    put("mesh_load", "tetra_binary.ply", binary_ply, 0)
    put("mesh_header", "tetra_binary.ply", binary_ply, 0)
    ascii_ply = ("ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                 "end_header\n" + "".join("%g %g %g\n" % v for v in box)
                 + "".join("3 %d %d %d\n" % f for f in faces))
    put("mesh_load", "tetra_ascii.ply", ascii_ply, 0)
    put("mesh_header", "tetra_ascii.ply", ascii_ply, 0)
    buffer = b"".join(struct.pack("<3f", *v) for v in box) + b"".join(
        struct.pack("<3H", *f) for f in faces)
    import base64
    gltf = {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0},
                                                                 "indices": 1}]}],
            "buffers": [{"byteLength": len(buffer), "uri": "data:application/octet-stream;base64,"
                         + base64.b64encode(buffer).decode()}],
            "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 48},
                            {"buffer": 0, "byteOffset": 48, "byteLength": 24}],
            "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3",
                           "min": [0, 0, 0], "max": [0.05, 0.05, 0.05]},
                          {"bufferView": 1, "componentType": 5123, "count": 12,
                           "type": "SCALAR"}]}
    put("mesh_load", "tetra.gltf", json.dumps(gltf), 4)

    # ONNX models of the network scorer's tests.
    models = os.path.join(work, "models")
    os.makedirs(models)
    subprocess.run([sys.executable, os.path.join(ROOT, "tests", "sessions", "make_quality_model.py"),
                    "models", models], check=True)
    for name in ("six.onnx", "nhwc.onnx", "binary.onnx", "named_batch.onnx"):
        put("onnx_inputs", name, read(os.path.join(models, name)))


def make_serve_requests(binary, session_out):
    """The viewer server's fixture, serve_requests/root (the tiny session's run, a Dex-Net dataset
    of two shards, its audit), and requests of every route, good and bad, in which
    @SESSION-RUN-ID@, @DATASET-RUN-ID@, @AUDIT-RUN-ID@@@ (as long as an id) and @TOKEN@ stand for
    what the target fills in."""
    root = os.path.join(HERE, "serve_requests", "root")
    shutil.rmtree(root, ignore_errors=True)
    shutil.copytree(session_out, os.path.join(root, "session"))
    tensors = os.path.join(root, "dataset", "tensors")
    os.makedirs(tensors)
    rng = np.random.default_rng(4)
    for shard in range(2):
        free = (rng.uniform(size=12) > 0.2).astype(np.uint32)
        metric = np.where(free == 1, rng.uniform(0, 0.01, 12), 0).astype(np.float32)
        images = np.full((12, 32, 32, 1), 0.7, np.float32)
        images[:, 10:22, 12:20, 0] = 0.65
        for field, array in (("robust_ferrari_canny", metric), ("collision_free", free),
                             ("depth_ims_tf_table", images)):
            np.savez_compressed(os.path.join(tensors, "%s_%05d.npz" % (field, shard)),
                                arr_0=array)
    subprocess.run([binary, "audit", "dataset", "--out", "audit", "--seed", "1"], cwd=root,
                   check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    # The runs' data without their figures and pages (they change with every look of a figure),
    # each manifest listing what is kept.
    for run_folder in ("session", "audit"):
        folder = os.path.join(root, run_folder)
        with open(os.path.join(folder, "manifest.json")) as f:
            manifest = json.load(f)
        kept = [a for a in manifest["artifacts"]
                if not a["path"].endswith((".png", ".svg", ".pdf", ".html", "timings.json")) or
                a["path"] == "color.png"]
        for a in manifest["artifacts"]:
            if a not in kept and os.path.exists(os.path.join(folder, a["path"])):
                os.remove(os.path.join(folder, a["path"]))
        manifest["artifacts"] = kept
        with open(os.path.join(folder, "manifest.json"), "w") as f:
            json.dump(manifest, f, indent=2)

    def get(path, headers="X-Graspscope-Token: @TOKEN@\r\n"):
        return "GET %s HTTP/1.1\r\nHost: 127.0.0.1\r\n%s\r\n" % (path, headers)

    def post(path, body, headers="X-Graspscope-Token: @TOKEN@\r\n",
             kind="application/json"):
        return ("POST %s HTTP/1.1\r\nHost: 127.0.0.1\r\n%sContent-Type: %s\r\n"
                "Content-Length: %d\r\n\r\n%s" % (path, headers, kind, len(body), body))

    requests = {
        "index": get("/"),
        "runs": get("/api/runs"),
        "runs_by_cookie": get("/api/runs", "Cookie: graspscope_token=@TOKEN@\r\n"),
        "runs_by_query": get("/api/runs?token=@TOKEN@", ""),
        "run": get("/api/runs/@SESSION-RUN-ID@"),
        "session": get("/api/runs/@SESSION-RUN-ID@/session"),
        "depth": get("/api/runs/@SESSION-RUN-ID@/depth.png"),
        "crop": get("/api/runs/@SESSION-RUN-ID@/crop.png?run=0&grasp=1"),
        "file": get("/api/runs/@SESSION-RUN-ID@/files/results.json"),
        "file_traversal": get("/api/runs/@SESSION-RUN-ID@/files/%2e%2e/%2e%2e/etc/passwd"),
        "labels_of_session": get("/api/runs/@SESSION-RUN-ID@/labels"),
        "dataset": get("/api/runs/@DATASET-RUN-ID@/dataset"),
        "bins": get("/api/runs/@DATASET-RUN-ID@/bins?method=jenks&classes=4&metric=robust_ferrari_canny"),
        "threshold": get("/api/runs/@DATASET-RUN-ID@/bins?method=threshold&threshold=0.002"),
        "datapoints": get("/api/runs/@DATASET-RUN-ID@/datapoints?method=percentile&classes=3&class=1"
                          "&order=edge&page=0&per_page=5"),
        "filtered": get("/api/runs/@DATASET-RUN-ID@/datapoints?filter=robust_ferrari_canny%20%3E%200.004"
                        "%20and%20not%20(collision_free%20%3D%3D%200)&order=random&seed=3"),
        "datapoint": get("/api/runs/@DATASET-RUN-ID@/datapoint.png?index=5&field=depth_ims_tf_table"),
        "audit": get("/api/runs/@AUDIT-RUN-ID@@@/audit"),
        "label": post("/api/labels", '{"run": "@DATASET-RUN-ID@", "index": 2, "value": "3", '
                      '"note": "edge", "tags": ["a"]}'),
        "label_grasp": post("/api/labels", '{"run": "@SESSION-RUN-ID@", "part": 0, "grasp": 1, '
                            '"value": "good", "user": "other"}'),
        "undo": post("/api/labels/undo", '{"run": "@DATASET-RUN-ID@", "index": 2}'),
        "label_wrong_type": post("/api/labels", "run=1", kind="text/plain"),
        "label_other_origin": post("/api/labels", '{"run": "@DATASET-RUN-ID@", "index": 1}',
                                   "X-Graspscope-Token: @TOKEN@\r\nOrigin: http://evil\r\n"),
        "no_token": get("/api/runs", ""),
        "foreign_host": get("/api/runs").replace("Host: 127.0.0.1", "Host: evil.example"),
        "chunked": ("POST /api/labels HTTP/1.1\r\nHost: 127.0.0.1\r\n"
                    "X-Graspscope-Token: @TOKEN@\r\nContent-Type: application/json\r\n"
                    "Transfer-Encoding: chunked\r\n\r\n5\r\n{\"run\r\n0\r\n\r\n"),
        "keep_alive_twice": get("/api/runs") + get("/api/runs/@AUDIT-RUN-ID@@@"),
        "long_length": post("/api/labels", "{}").replace("Content-Length: 2",
                                                         "Content-Length: 99999999999"),
    }
    for name, text in requests.items():
        put("serve_requests", name + ".http", text)


if __name__ == "__main__":
    main()
