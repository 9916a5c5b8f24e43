#!/usr/bin/python3
"""An independent NumPy + SciPy Ferrari-Canny epsilon for parallel-jaw grasps on a triangle mesh,
written the way Berkeley's dex-net writes it in Python: vectorised NumPy, Moller-Trumbore over
every triangle (no acceleration structure) and scipy.spatial.ConvexHull for the wrench hull.

It is (a) the Python peer of graspscope's C++ Ferrari-Canny benchmark and (b) the independent
reference in graspscope's tests. The conventions are graspscope's:

  grasp       centre c, unit jaw axis a, opening width w (metres), in the mesh's own frame.
              Jaw 1 starts at c - (w/2) a and closes along d1 = +a; jaw 2 starts at c + (w/2) a
              and closes along d2 = -a. Each jaw casts a ray for t in (0, w]; its contact is the
              nearest triangle hit. No hit, or a nearest hit on a back face (outward normal
              (b-a)x(c-a) has positive dot with the ray: the jaw starts inside), means no contact
              and epsilon 0. Contact normal n = -(outward face normal), i.e. inward.
  force       m_i = max(d_i . n_i, 0).
  tangents    k = argmin_k |n_k| (first on ties); t1 = normalize(n x e_k); t2 = n x t1.
  cone edges  f_ij = m_i (n_i + mu (cos(2 pi j/F) t1 + sin(2 pi j/F) t2)), j = 0..F-1.
  wrenches    [f_ij ; s (p_i - com) x f_ij]; soft fingers add [0 ; +/- m_i s pi r^2 mu n_i].
  torque s    default 1 / median(max corner of the bounding box of (vertices - com)), com the
              centre of mass of the solid (uniform density, signed tetrahedra).
  epsilon     ConvexHull of the wrench columns; a Qhull error or a rank-deficient (< 6) wrench
              set gives 0; if every facet offset is < 0 (origin strictly inside) epsilon is
              min(-offset), else 0.
  closure     both contacts exist, angle(n1, p2 - p1) <= atan(mu), angle(n2, p1 - p2) <= atan(mu).

Mesh mode (benchmark peer):
    /usr/bin/python3 bench/ferrari_canny_numpy.py --mesh MESH.{obj,ply} --grasps G.npy \\
        [--out EPS.npy] [--seconds S] [--friction MU] [--cone-facets F] [--finger-radius R] \\
        [--torque-scale S] [--no-soft-fingers]
  G.npy is float64 N x 7 rows [cx, cy, cz, ax, ay, az, width]. Prints one JSON line
  {"evaluations", "seconds", "evaluations_per_second", "torque_scale", "com", ...}; only the
  evaluation loop (ray casting + wrenches + hull, per grasp) is timed.

Reference mode (tests):
    /usr/bin/python3 bench/ferrari_canny_numpy.py --contacts CONTACTS.json
  prints {"epsilon": [...], "force_closure": [...]} computed from the given contacts.

Needs numpy and scipy only.
"""

import argparse
import json
import math
import sys
import time

import numpy as np
import scipy.spatial

try:  # scipy >= 1.8 exports it here; older versions only under scipy.spatial.qhull.
    QhullError = scipy.spatial.QhullError
except AttributeError:  # pragma: no cover
    from scipy.spatial.qhull import QhullError

DEFAULT_FRICTION = 0.5
DEFAULT_CONE_FACETS = 8
DEFAULT_FINGER_RADIUS = 0.005
# Moller-Trumbore: |det| below this (metres^2, the scale of the triangle's area times |d|) is a
# ray parallel to the triangle plane, never a hit.
PARALLEL_EPS = 1e-15


# --------------------------------------------------------------------------------------------
# Mesh loading
# --------------------------------------------------------------------------------------------

def load_obj(path):
    """ASCII OBJ: 'v x y z' and 'f i j k ...' lines (1-based, negative = relative, i/j/k forms),
    polygons fan-triangulated. Returns (V float64 (n,3), F int64 (m,3))."""
    verts, faces = [], []
    with open(path, "r", encoding="utf-8", errors="replace") as fh:
        for line in fh:
            parts = line.split()
            if not parts:
                continue
            if parts[0] == "v":
                verts.append([float(x) for x in parts[1:4]])
            elif parts[0] == "f":
                idx = []
                for tok in parts[1:]:
                    i = int(tok.split("/")[0])
                    idx.append(i - 1 if i > 0 else len(verts) + i)
                for k in range(1, len(idx) - 1):
                    faces.append([idx[0], idx[k], idx[k + 1]])
    return np.asarray(verts, dtype=np.float64).reshape(-1, 3), \
        np.asarray(faces, dtype=np.int64).reshape(-1, 3)


_PLY_TYPES = {
    "char": "i1", "int8": "i1", "uchar": "u1", "uint8": "u1",
    "short": "i2", "int16": "i2", "ushort": "u2", "uint16": "u2",
    "int": "i4", "int32": "i4", "uint": "u4", "uint32": "u4",
    "float": "f4", "float32": "f4", "double": "f8", "float64": "f8",
}


def _fan(polys):
    tris = []
    for p in polys:
        for k in range(1, len(p) - 1):
            tris.append([p[0], p[k], p[k + 1]])
    return tris


def load_ply(path):
    """PLY: ascii, binary_little_endian or binary_big_endian; vertex x, y, z of any scalar type;
    face 'list <count> <index> vertex_indices' (or vertex_index), polygons fan-triangulated;
    other elements and properties skipped."""
    with open(path, "rb") as fh:
        data = fh.read()
    end = data.find(b"end_header")
    if not data.startswith(b"ply") or end < 0:
        raise ValueError(f"{path}: not a PLY file")
    nl = data.find(b"\n", end)
    body = data[nl + 1:]
    header = data[:end].decode("ascii", errors="replace").splitlines()
    fmt, elements = None, []  # elements: [name, count, [(name, type) or (name, ('list', ct, it))]]
    for line in header:
        parts = line.split()
        if not parts:
            continue
        if parts[0] == "format":
            fmt = parts[1]
        elif parts[0] == "element":
            elements.append([parts[1], int(parts[2]), []])
        elif parts[0] == "property":
            if parts[1] == "list":
                elements[-1][2].append((parts[4], ("list", _PLY_TYPES[parts[2]], _PLY_TYPES[parts[3]])))
            else:
                elements[-1][2].append((parts[2], _PLY_TYPES[parts[1]]))
    if fmt not in ("ascii", "binary_little_endian", "binary_big_endian"):
        raise ValueError(f"{path}: unsupported PLY format {fmt!r}")
    verts = None
    tris = []
    face_names = ("vertex_indices", "vertex_index")

    if fmt == "ascii":
        tokens = body.decode("ascii", errors="replace").split()
        pos = 0
        for name, count, props in elements:
            has_list = any(isinstance(t, tuple) for _, t in props)
            if not has_list:
                n = len(props)
                block = np.asarray(tokens[pos:pos + n * count], dtype=np.float64).reshape(count, n)
                pos += n * count
                if name == "vertex":
                    cols = [p for p, _ in props]
                    verts = block[:, [cols.index("x"), cols.index("y"), cols.index("z")]]
                continue
            polys = []
            for _ in range(count):
                for pname, ptype in props:
                    if isinstance(ptype, tuple):
                        k = int(tokens[pos])
                        vals = [int(float(x)) for x in tokens[pos + 1:pos + 1 + k]]
                        pos += 1 + k
                        if name == "face" and pname in face_names:
                            polys.append(vals)
                    else:
                        pos += 1
            if name == "face":
                tris.extend(_fan(polys))
    else:
        endian = "<" if fmt == "binary_little_endian" else ">"
        pos = 0
        for name, count, props in elements:
            has_list = any(isinstance(t, tuple) for _, t in props)
            if not has_list:
                dt = np.dtype([(p, endian + t) for p, t in props])
                block = np.frombuffer(body, dtype=dt, count=count, offset=pos)
                pos += dt.itemsize * count
                if name == "vertex":
                    verts = np.stack([block["x"], block["y"], block["z"]], axis=1).astype(np.float64)
                continue
            # Fast path: one list property of triangles (plus fixed-size scalars) - try count=3.
            fast = None
            try:
                fields = []
                for p, t in props:
                    if isinstance(t, tuple):
                        fields.append((p + "_n", endian + t[1]))
                        fields.append((p, endian + t[2], (3,)))
                    else:
                        fields.append((p, endian + t))
                dt = np.dtype(fields)
                block = np.frombuffer(body, dtype=dt, count=count, offset=pos)
                lists = [p for p, t in props if isinstance(t, tuple)]
                if all(np.all(block[p + "_n"] == 3) for p in lists):
                    fast = (block, dt.itemsize * count)
            except ValueError:
                fast = None
            if fast is not None:
                block, size = fast
                pos += size
                if name == "face":
                    for p in face_names:
                        if p in block.dtype.names:
                            tris.extend(np.asarray(block[p], dtype=np.int64).tolist())
                            break
                continue
            polys = []
            for _ in range(count):
                for pname, ptype in props:
                    if isinstance(ptype, tuple):
                        cdt, idt = np.dtype(endian + ptype[1]), np.dtype(endian + ptype[2])
                        k = int(np.frombuffer(body, dtype=cdt, count=1, offset=pos)[0])
                        pos += cdt.itemsize
                        vals = np.frombuffer(body, dtype=idt, count=k, offset=pos).tolist()
                        pos += idt.itemsize * k
                        if name == "face" and pname in face_names:
                            polys.append(vals)
                    else:
                        pos += np.dtype(ptype).itemsize
            if name == "face":
                tris.extend(_fan(polys))
    if verts is None:
        raise ValueError(f"{path}: no vertex element")
    return np.asarray(verts, dtype=np.float64), np.asarray(tris, dtype=np.int64).reshape(-1, 3)


def load_mesh(path):
    with open(path, "rb") as fh:
        magic = fh.read(3)
    if magic == b"ply":
        V, F = load_ply(path)
    else:
        V, F = load_obj(path)
    if len(F) == 0:
        raise ValueError(f"{path}: no triangles")
    if F.min() < 0 or F.max() >= len(V):
        raise ValueError(f"{path}: face index out of range")
    return V, F


# --------------------------------------------------------------------------------------------
# Mass properties and torque scale
# --------------------------------------------------------------------------------------------

def center_of_mass(vertices, faces):
    """Centre of mass of the closed solid (uniform density): the signed tetrahedra (origin, a, b,
    c) with volume dot(a, cross(b, c)) / 6 and centroid (a + b + c) / 4. A mesh of zero volume
    falls back to the mean vertex."""
    tri = vertices[faces]
    a, b, c = tri[:, 0], tri[:, 1], tri[:, 2]
    w = np.einsum("ij,ij->i", a, np.cross(b, c)) / 6.0
    vol = w.sum()
    if not np.isfinite(vol) or abs(vol) <= 1e-300:
        return vertices.mean(axis=0)
    return (w[:, None] * (a + b + c) / 4.0).sum(axis=0) / vol


def default_torque_scale(vertices, com):
    """1 / median of the maximum corner of the bounding box of (vertices - com)."""
    corner = (vertices - com).max(axis=0)
    med = float(np.median(corner))
    if not np.isfinite(med) or med <= 0:
        raise ValueError("cannot derive a torque scale from the mesh (median extent <= 0)")
    return 1.0 / med


# --------------------------------------------------------------------------------------------
# Contacts by ray casting
# --------------------------------------------------------------------------------------------

class Mesh:
    """Triangles with the per-triangle data Moller-Trumbore needs, computed once per mesh."""

    def __init__(self, vertices, faces):
        self.vertices = np.asarray(vertices, dtype=np.float64)
        self.faces = np.asarray(faces, dtype=np.int64)
        tri = self.vertices[self.faces]
        self.v0 = tri[:, 0]
        self.e1 = tri[:, 1] - tri[:, 0]
        self.e2 = tri[:, 2] - tri[:, 0]
        n = np.cross(self.e1, self.e2)
        norm = np.linalg.norm(n, axis=1, keepdims=True)
        with np.errstate(invalid="ignore", divide="ignore"):
            self.normals = np.where(norm > 0, n / norm, 0.0)  # outward unit normals


def cast_jaws(mesh, center, axis, width):
    """The two jaw contacts of one grasp. Returns ((p1, n1, d1), (p2, n2, d2)) with inward normals
    n, or None for a jaw without a contact (no hit in (0, w], or the nearest hit a back face)."""
    center = np.asarray(center, dtype=np.float64)
    axis = np.asarray(axis, dtype=np.float64)
    norm = np.linalg.norm(axis)
    if not (width > 0) or not (norm > 0) or not np.all(np.isfinite(center)):
        return None, None
    axis = axis / norm
    origins = np.stack([center - 0.5 * width * axis, center + 0.5 * width * axis])  # (2, 3)
    dirs = np.stack([axis, -axis])                                                   # (2, 3)
    # Vectorised Moller-Trumbore, both rays against every triangle: arrays (2, T).
    pvec = np.cross(dirs[:, None, :], mesh.e2[None, :, :])
    det = np.einsum("tc,rtc->rt", mesh.e1, pvec)
    ok = np.abs(det) > PARALLEL_EPS
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    tvec = origins[:, None, :] - mesh.v0[None, :, :]
    u = np.einsum("rtc,rtc->rt", tvec, pvec) * inv
    qvec = np.cross(tvec, mesh.e1[None, :, :])
    v = np.einsum("rc,rtc->rt", dirs, qvec) * inv
    t = np.einsum("tc,rtc->rt", mesh.e2, qvec) * inv
    hit = ok & (u >= 0.0) & (v >= 0.0) & (u + v <= 1.0) & (t > 0.0) & (t <= width)
    out = []
    for r in range(2):
        if not hit[r].any():
            out.append(None)
            continue
        tr = np.where(hit[r], t[r], np.inf)
        k = int(np.argmin(tr))  # first triangle on ties
        n_out = mesh.normals[k]
        if float(n_out @ dirs[r]) > 0.0:  # back face: the jaw starts inside the object
            out.append(None)
            continue
        out.append((origins[r] + tr[k] * dirs[r], -n_out, dirs[r]))
    return out[0], out[1]


# --------------------------------------------------------------------------------------------
# Wrenches, epsilon, force closure
# --------------------------------------------------------------------------------------------

def tangent_basis(n):
    k = int(np.argmin(np.abs(n)))  # first index on ties
    e = np.zeros(3)
    e[k] = 1.0
    t1 = np.cross(n, e)
    t1 /= np.linalg.norm(t1)
    t2 = np.cross(n, t1)
    return t1, t2


def wrench_columns(points, normals, approaches, com, torque_scale, friction=DEFAULT_FRICTION,
                   cone_facets=DEFAULT_CONE_FACETS, soft_fingers=True,
                   finger_radius=DEFAULT_FINGER_RADIUS):
    """6 x M wrench matrix: F cone edges per contact (and two torsion columns per contact with soft
    fingers). points, normals (inward unit), approaches (closing directions d): (C, 3)."""
    points = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    normals = np.asarray(normals, dtype=np.float64).reshape(-1, 3)
    approaches = np.asarray(approaches, dtype=np.float64).reshape(-1, 3)
    com = np.asarray(com, dtype=np.float64)
    ang = 2.0 * np.pi * np.arange(cone_facets) / cone_facets
    cs, sn = np.cos(ang), np.sin(ang)
    cols = []
    for p, n, d in zip(points, normals, approaches):
        m = max(float(d @ n), 0.0)
        t1, t2 = tangent_basis(n)
        f = m * (n[None, :] + friction * (cs[:, None] * t1[None, :] + sn[:, None] * t2[None, :]))
        tau = torque_scale * np.cross((p - com)[None, :], f)
        cols.append(np.hstack([f, tau]))
        if soft_fingers:
            tz = m * torque_scale * np.pi * finger_radius ** 2 * friction * n
            cols.append(np.array([[0.0, 0.0, 0.0, *tz], [0.0, 0.0, 0.0, *(-tz)]]))
    if not cols:
        return np.zeros((6, 0))
    return np.vstack(cols).T


def epsilon_from_columns(columns):
    """Ferrari-Canny epsilon of a 6 x M wrench matrix: the radius of the largest origin-centred
    ball inside the convex hull of the columns, 0 when the origin is not strictly inside or the
    hull is degenerate."""
    W = np.asarray(columns, dtype=np.float64)
    if W.ndim != 2 or W.shape[0] != 6 or W.shape[1] < 7 or not np.all(np.isfinite(W)):
        return 0.0
    pts = W.T
    # A wrench set spanning fewer than 6 dimensions has an empty interior (e.g. two hard contacts,
    # which never resist torsion about the line through them); Qhull may or may not notice.
    if np.linalg.matrix_rank(pts - pts.mean(axis=0)) < 6:
        return 0.0
    try:
        hull = scipy.spatial.ConvexHull(pts)
    except (QhullError, ValueError):
        return 0.0
    offsets = hull.equations[:, -1]
    if np.all(offsets < 0.0):
        return float(np.min(-offsets))
    return 0.0


def _angle(u, v):
    cr = np.linalg.norm(np.cross(u, v))
    return math.atan2(cr, float(np.dot(u, v)))


def force_closure(p1, n1, p2, n2, friction=DEFAULT_FRICTION):
    """Two-contact force closure: each line of action p1 -> p2 (p2 -> p1) lies in the friction
    cone (half-angle atan(mu)) about the inward normal n1 (n2). A missing contact (None) fails."""
    if p1 is None or p2 is None or n1 is None or n2 is None:
        return False
    p1, n1, p2, n2 = (np.asarray(x, dtype=np.float64) for x in (p1, n1, p2, n2))
    v = p2 - p1
    if not np.linalg.norm(v) > 0:
        return False
    half = math.atan(friction)
    return bool(_angle(n1, v) <= half and _angle(n2, -v) <= half)


def grasp_epsilon(mesh, grasp, com, torque_scale, friction, cone_facets, soft_fingers,
                  finger_radius):
    """One evaluation: contacts by ray casting, wrenches, hull."""
    c1, c2 = cast_jaws(mesh, grasp[0:3], grasp[3:6], float(grasp[6]))
    if c1 is None or c2 is None:
        return 0.0
    W = wrench_columns([c1[0], c2[0]], [c1[1], c2[1]], [c1[2], c2[2]], com, torque_scale,
                       friction, cone_facets, soft_fingers, finger_radius)
    return epsilon_from_columns(W)


# --------------------------------------------------------------------------------------------
# Command line
# --------------------------------------------------------------------------------------------

def run_contacts(path):
    with open(path, "r", encoding="utf-8") as fh:
        spec = json.load(fh)
    com = np.asarray(spec["com"], dtype=np.float64)
    s = float(spec["torque_scale"])
    mu = float(spec.get("friction", DEFAULT_FRICTION))
    F = int(spec.get("cone_facets", DEFAULT_CONE_FACETS))
    soft = bool(spec.get("soft_fingers", True))
    r = float(spec.get("finger_radius", DEFAULT_FINGER_RADIUS))
    eps, fc = [], []
    for g in spec["grasps"]:
        P, N, D = g.get("contacts"), g.get("normals"), g.get("approach")
        if P is None or N is None or D is None or len(P) != 2 or any(x is None for x in P):
            eps.append(0.0)
            fc.append(False)
            continue
        W = wrench_columns(P, N, D, com, s, mu, F, soft, r)
        eps.append(epsilon_from_columns(W))
        fc.append(force_closure(P[0], N[0], P[1], N[1], mu))
    json.dump({"epsilon": eps, "force_closure": fc}, sys.stdout)
    sys.stdout.write("\n")


def run_mesh(args):
    V, F = load_mesh(args.mesh)
    mesh = Mesh(V, F)
    grasps = np.load(args.grasps).astype(np.float64)
    if grasps.ndim != 2 or grasps.shape[1] != 7:
        raise SystemExit(f"{args.grasps}: expected an N x 7 array, got shape {grasps.shape}")
    com = center_of_mass(mesh.vertices, mesh.faces)
    s = args.torque_scale if args.torque_scale is not None else default_torque_scale(mesh.vertices, com)
    soft = not args.no_soft_fingers
    params = (com, s, args.friction, args.cone_facets, soft, args.finger_radius)

    eps = np.zeros(len(grasps))
    evaluations = 0
    start = time.perf_counter()
    while True:
        for i, g in enumerate(grasps):
            eps[i] = grasp_epsilon(mesh, g, *params)
        evaluations += len(grasps)
        elapsed = time.perf_counter() - start
        if args.seconds is None or elapsed >= args.seconds or len(grasps) == 0:
            break
    if args.out:
        np.save(args.out, eps)
    print(json.dumps({
        "evaluations": evaluations,
        "seconds": elapsed,
        "evaluations_per_second": evaluations / elapsed if elapsed > 0 else 0.0,
        "torque_scale": s,
        "com": com.tolist(),
        "grasps": len(grasps),
        "triangles": len(mesh.faces),
        "positive": int(np.count_nonzero(eps > 0)),
    }))


def main(argv=None):
    ap = argparse.ArgumentParser(
        description="NumPy + SciPy (dex-net style) parallel-jaw Ferrari-Canny epsilon: the Python\n"
                    "peer of graspscope's C++ version and the independent reference of its tests.",
        epilog="mesh mode:\n"
               "  --mesh M --grasps G.npy: G is float64 N x 7, rows [cx cy cz ax ay az width] in the\n"
               "  mesh frame; jaw 1 starts at c - (w/2) a closing along +a, jaw 2 at c + (w/2) a\n"
               "  closing along -a. Prints one JSON line {evaluations, seconds,\n"
               "  evaluations_per_second, torque_scale, com, grasps, triangles, positive}; only the\n"
               "  evaluation loop (ray casting + wrenches + hull per grasp) is timed.\n"
               "reference mode:\n"
               "  --contacts C.json: {com, torque_scale, friction, cone_facets, soft_fingers,\n"
               "  finger_radius, grasps: [{contacts: [p1, p2], normals: [n1, n2] (inward),\n"
               "  approach: [d1, d2]}]}; prints {\"epsilon\": [...], \"force_closure\": [...]}.\n"
               "  The mesh options do not apply; the JSON carries the parameters.",
        formatter_class=argparse.RawDescriptionHelpFormatter)
    mode = ap.add_mutually_exclusive_group(required=True)
    mode.add_argument("--mesh", metavar="FILE",
                      help="triangle mesh: ASCII OBJ, ASCII or binary PLY (outward winding)")
    mode.add_argument("--contacts", metavar="FILE.json",
                      help="reference mode: epsilon and force closure from given contacts")
    ap.add_argument("--grasps", metavar="FILE.npy", help="N x 7 float64 grasps (mesh mode)")
    ap.add_argument("--out", metavar="FILE.npy", help="write the N epsilons (float64) here")
    ap.add_argument("--seconds", type=float, metavar="S",
                    help="repeat the whole evaluation loop until at least S seconds have passed")
    ap.add_argument("--friction", type=float, default=DEFAULT_FRICTION, metavar="MU",
                    help="friction coefficient mu (default %(default)s)")
    ap.add_argument("--cone-facets", type=int, default=DEFAULT_CONE_FACETS, metavar="F",
                    help="friction-cone edges per contact (default %(default)s)")
    ap.add_argument("--finger-radius", type=float, default=DEFAULT_FINGER_RADIUS, metavar="R",
                    help="soft-finger contact radius in metres (default %(default)s)")
    ap.add_argument("--torque-scale", type=float, default=None, metavar="S",
                    help="torque scale s (default: 1 / median max corner of the mesh's bounding "
                         "box about its centre of mass)")
    ap.add_argument("--no-soft-fingers", action="store_true",
                    help="hard point contacts: no torsion columns (soft fingers are the default)")
    args = ap.parse_args(argv)
    if args.contacts:
        run_contacts(args.contacts)
        return
    if not args.grasps:
        ap.error("--mesh needs --grasps")
    if args.cone_facets < 1:
        ap.error("--cone-facets must be >= 1")
    run_mesh(args)


if __name__ == "__main__":
    main()
