#!/usr/bin/python3
"""Writes the benchmark meshes: closed geodesic icospheres of radius 0.05 m centred at the origin.

Each icosahedron face is split into f*f triangles (frequency f, 20 f^2 triangles in all), the
vertices are pushed onto the sphere and the shared ones merged, so the mesh is watertight with
outward (counter-clockwise) faces. Output is binary little-endian PLY (vertex float x,y,z; face
list uchar int vertex_indices): sphere_1k.ply (980 triangles), sphere_10k.ply (9,680) and
sphere_100k.ply (100,820).

Usage: /usr/bin/python3 bench/make_bench_meshes.py OUT_DIR
Needs numpy only.
"""

import os
import sys

import numpy as np

RADIUS = 0.05
# name -> geodesic frequency; triangles = 20 * f^2.
MESHES = {"sphere_1k.ply": 7, "sphere_10k.ply": 22, "sphere_100k.ply": 71}


def icosahedron():
    """Unit icosahedron: (12, 3) vertices and (20, 3) outward counter-clockwise faces."""
    t = (1.0 + 5.0**0.5) / 2.0
    v = np.array(
        [[-1, t, 0], [1, t, 0], [-1, -t, 0], [1, -t, 0],
         [0, -1, t], [0, 1, t], [0, -1, -t], [0, 1, -t],
         [t, 0, -1], [t, 0, 1], [-t, 0, -1], [-t, 0, 1]],
        dtype=np.float64)
    v /= np.linalg.norm(v, axis=1, keepdims=True)
    f = np.array(
        [[0, 11, 5], [0, 5, 1], [0, 1, 7], [0, 7, 10], [0, 10, 11],
         [1, 5, 9], [5, 11, 4], [11, 10, 2], [10, 7, 6], [7, 1, 8],
         [3, 9, 4], [3, 4, 2], [3, 2, 6], [3, 6, 8], [3, 8, 9],
         [4, 9, 5], [2, 4, 11], [6, 2, 10], [8, 6, 7], [9, 8, 1]],
        dtype=np.int64)
    return v, f


def geodesic_sphere(freq, radius):
    """Closed sphere with 20 * freq^2 triangles, vertices merged across face borders."""
    base_v, base_f = icosahedron()
    # Barycentric grid of one face: points (i, j) with i + j <= freq, weight on corners a, b, c.
    grid = [(i, j) for i in range(freq + 1) for j in range(freq + 1 - i)]
    index = {p: k for k, p in enumerate(grid)}
    w = np.array([[freq - i - j, i, j] for i, j in grid], dtype=np.float64) / freq
    local_tris = []
    for i in range(freq):
        for j in range(freq - i):
            # Keeps the corner order a -> b -> c of the parent face, so orientation is preserved.
            local_tris.append((index[(i, j)], index[(i + 1, j)], index[(i, j + 1)]))
            if i + j < freq - 1:
                local_tris.append((index[(i + 1, j)], index[(i + 1, j + 1)], index[(i, j + 1)]))
    local_tris = np.array(local_tris, dtype=np.int64)

    corners = base_v[base_f]  # (20, 3 corners, 3 coords)
    points = np.einsum("gk,fkc->fgc", w, corners).reshape(-1, 3)
    tris = (local_tris[None, :, :] + (np.arange(20) * len(grid))[:, None, None]).reshape(-1, 3)

    points /= np.linalg.norm(points, axis=1, keepdims=True)
    # Merge the copies of border vertices: they are the same point up to rounding.
    keys = np.round(points * 1e9).astype(np.int64)
    _, first, inverse = np.unique(keys, axis=0, return_index=True, return_inverse=True)
    vertices = points[first] * radius
    faces = inverse.reshape(-1)[tris]
    return vertices.astype(np.float32), faces.astype(np.int32)


def write_binary_ply(path, vertices, faces):
    header = (
        "ply\nformat binary_little_endian 1.0\n"
        "comment graspscope benchmark mesh\n"
        f"element vertex {len(vertices)}\n"
        "property float x\nproperty float y\nproperty float z\n"
        f"element face {len(faces)}\n"
        "property list uchar int vertex_indices\n"
        "end_header\n")
    face_rec = np.dtype([("n", "u1"), ("idx", "<i4", (3,))])
    face_data = np.empty(len(faces), dtype=face_rec)
    face_data["n"] = 3
    face_data["idx"] = faces
    with open(path, "wb") as out:
        out.write(header.encode("ascii"))
        out.write(vertices.astype("<f4").tobytes())
        out.write(face_data.tobytes())


def check_closed(faces):
    """Every undirected edge must be used exactly twice, once in each direction."""
    e = np.concatenate([faces[:, [0, 1]], faces[:, [1, 2]], faces[:, [2, 0]]])
    directed = np.unique(e, axis=0)
    if len(directed) != len(e):
        return False
    undirected, counts = np.unique(np.sort(e, axis=1), axis=0, return_counts=True)
    return bool(np.all(counts == 2))


def main():
    if len(sys.argv) != 2:
        sys.exit(f"usage: {sys.argv[0]} OUT_DIR")
    out_dir = sys.argv[1]
    os.makedirs(out_dir, exist_ok=True)
    for name, freq in MESHES.items():
        vertices, faces = geodesic_sphere(freq, RADIUS)
        if not check_closed(faces):
            sys.exit(f"{name}: mesh is not closed")
        # Outward orientation: the signed volume must be positive.
        tri = vertices[faces].astype(np.float64)
        volume = np.einsum("ij,ij->i", tri[:, 0], np.cross(tri[:, 1], tri[:, 2])).sum() / 6.0
        if volume <= 0:
            sys.exit(f"{name}: faces point inwards")
        path = os.path.join(out_dir, name)
        write_binary_ply(path, vertices, faces)
        print(f"{path}: {len(vertices)} vertices, {len(faces)} triangles")


if __name__ == "__main__":
    main()
