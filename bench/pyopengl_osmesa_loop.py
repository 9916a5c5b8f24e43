#!/usr/bin/python3
"""The raw OSMesa render loop of bench/raw_osmesa_loop.cpp in Python with PyOpenGL.

This is the Python peer (the way pyrender drives OSMesa): a 640x480 core-profile 3.3 context
made current on a numpy colour buffer, the binary PLY (vertex float x,y,z; face list uchar int
vertex_indices) uploaded once as VBO + EBO + VAO, then for N frames a new seeded random look-at
camera about 0.7 m from the origin, clear, draw, and the depth buffer read back as float32. Only
the N-frame loop is timed (after one untimed warm-up frame). PyOpenGL's default per-call error
checking is left on, as pyrender leaves it. Prints "frames=N seconds=S fps=F" on stdout and the
renderer string and the last frame's hit-pixel count on stderr.

Usage: /usr/bin/python3 bench/pyopengl_osmesa_loop.py MESH.ply N
Needs Debian's python3-opengl and python3-numpy.
"""

import os
import sys
import time

os.environ["PYOPENGL_PLATFORM"] = "osmesa"  # must be set before OpenGL is imported

import ctypes  # noqa: E402

import numpy as np  # noqa: E402
from OpenGL import GL  # noqa: E402
from OpenGL import osmesa  # noqa: E402

WIDTH, HEIGHT = 640, 480
FX, FY, CX, CY = 525.0, 525.0, 319.5, 239.5
NEAR, FAR = 0.1, 2.0
DISTANCE = 0.7
SEED = 12345

VERTEX_SHADER = """#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 mvp;
void main() { gl_Position = mvp * vec4(position, 1.0); }
"""
FRAGMENT_SHADER = """#version 330 core
out vec4 color;
void main() { color = vec4(1.0); }
"""


def read_binary_ply(path):
    """Reads the benchmark PLY flavour; returns float32 (V, 3) vertices and uint32 (F, 3) faces."""
    with open(path, "rb") as f:
        data = f.read()
    end = data.find(b"end_header\n")
    if not data.startswith(b"ply") or end < 0:
        raise ValueError(f"{path}: not a PLY file")
    header = data[:end].decode("ascii").splitlines()
    body = data[end + len(b"end_header\n"):]
    if "format binary_little_endian 1.0" not in header:
        raise ValueError(f"{path}: not binary_little_endian")
    counts = {}
    vertex_props = []
    face_ok = False
    element = None
    for line in header:
        words = line.split()
        if words[:1] == ["element"]:
            element = words[1]
            counts[element] = int(words[2])
        elif words[:1] == ["property"] and element == "vertex":
            if words[1] != "float":
                raise ValueError(f"{path}: vertex property {words[2]} is not float")
            vertex_props.append(words[2])
        elif words[:1] == ["property"] and element == "face":
            face_ok = words[1:4] == ["list", "uchar", "int"]
    if vertex_props != ["x", "y", "z"] or not face_ok:
        raise ValueError(f"{path}: expected float x,y,z and list uchar int vertex_indices")
    nv, nf = counts.get("vertex", 0), counts.get("face", 0)
    vertices = np.frombuffer(body, dtype="<f4", count=nv * 3).reshape(nv, 3)
    rec = np.dtype([("n", "u1"), ("idx", "<i4", (3,))])
    faces = np.frombuffer(body, dtype=rec, count=nf, offset=nv * 12)
    if np.any(faces["n"] != 3):
        raise ValueError(f"{path}: only triangles are supported")
    idx = faces["idx"]
    if idx.size and (idx.min() < 0 or idx.max() >= nv):
        raise ValueError(f"{path}: vertex index out of range")
    return np.ascontiguousarray(vertices, np.float32), np.ascontiguousarray(idx, np.uint32)


def projection_from_intrinsics():
    """Row-major OpenGL projection consistent with the intrinsics (pixel centres at +0.5)."""
    p = np.zeros((4, 4))
    p[0, 0] = 2.0 * FX / WIDTH
    p[1, 1] = 2.0 * FY / HEIGHT
    p[0, 2] = 1.0 - 2.0 * (CX + 0.5) / WIDTH
    p[1, 2] = 2.0 * (CY + 0.5) / HEIGHT - 1.0
    p[2, 2] = -(FAR + NEAR) / (FAR - NEAR)
    p[2, 3] = -2.0 * FAR * NEAR / (FAR - NEAR)
    p[3, 2] = -1.0
    return p


def look_at_origin(eye):
    """Row-major world-to-camera matrix of a camera at eye looking at the origin."""
    fwd = -eye / np.linalg.norm(eye)
    up = np.array([0.0, 0.0, 1.0]) if abs(fwd[2]) <= 0.99 else np.array([0.0, 1.0, 0.0])
    right = np.cross(fwd, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, fwd)
    v = np.eye(4)
    v[0, :3], v[1, :3], v[2, :3] = right, true_up, -fwd
    v[:3, 3] = -v[:3, :3] @ eye
    return v


def compile_shader(kind, source):
    shader = GL.glCreateShader(kind)
    GL.glShaderSource(shader, source)
    GL.glCompileShader(shader)
    if GL.glGetShaderiv(shader, GL.GL_COMPILE_STATUS) != GL.GL_TRUE:
        raise RuntimeError(f"shader compile failed: {GL.glGetShaderInfoLog(shader)}")
    return shader


def build_program():
    program = GL.glCreateProgram()
    GL.glAttachShader(program, compile_shader(GL.GL_VERTEX_SHADER, VERTEX_SHADER))
    GL.glAttachShader(program, compile_shader(GL.GL_FRAGMENT_SHADER, FRAGMENT_SHADER))
    GL.glLinkProgram(program)
    if GL.glGetProgramiv(program, GL.GL_LINK_STATUS) != GL.GL_TRUE:
        raise RuntimeError(f"shader link failed: {GL.glGetProgramInfoLog(program)}")
    return program


def run(mesh_path, frames):
    vertices, faces = read_binary_ply(mesh_path)

    attribs = np.array(
        [osmesa.OSMESA_FORMAT, osmesa.OSMESA_RGBA,
         osmesa.OSMESA_DEPTH_BITS, 24,
         osmesa.OSMESA_STENCIL_BITS, 0,
         osmesa.OSMESA_ACCUM_BITS, 0,
         osmesa.OSMESA_PROFILE, osmesa.OSMESA_CORE_PROFILE,
         osmesa.OSMESA_CONTEXT_MAJOR_VERSION, 3,
         osmesa.OSMESA_CONTEXT_MINOR_VERSION, 3,
         0], dtype=np.int32)
    ctx = osmesa.OSMesaCreateContextAttribs(attribs, None)
    if not ctx:
        raise RuntimeError("OSMesaCreateContextAttribs failed")
    color = np.zeros((HEIGHT, WIDTH, 4), dtype=np.uint8)  # must outlive the context's use
    if not osmesa.OSMesaMakeCurrent(ctx, color, GL.GL_UNSIGNED_BYTE, WIDTH, HEIGHT):
        raise RuntimeError("OSMesaMakeCurrent failed")
    renderer = GL.glGetString(GL.GL_RENDERER).decode()
    version = GL.glGetString(GL.GL_VERSION).decode()
    print(f"renderer={renderer} version={version}", file=sys.stderr)

    vao = GL.glGenVertexArrays(1)
    GL.glBindVertexArray(vao)
    vbo, ebo = GL.glGenBuffers(2)
    GL.glBindBuffer(GL.GL_ARRAY_BUFFER, vbo)
    GL.glBufferData(GL.GL_ARRAY_BUFFER, vertices.nbytes, vertices, GL.GL_STATIC_DRAW)
    GL.glBindBuffer(GL.GL_ELEMENT_ARRAY_BUFFER, ebo)
    GL.glBufferData(GL.GL_ELEMENT_ARRAY_BUFFER, faces.nbytes, faces, GL.GL_STATIC_DRAW)
    GL.glVertexAttribPointer(0, 3, GL.GL_FLOAT, GL.GL_FALSE, 12, ctypes.c_void_p(0))
    GL.glEnableVertexAttribArray(0)

    program = build_program()
    GL.glUseProgram(program)
    mvp_location = GL.glGetUniformLocation(program, "mvp")
    GL.glViewport(0, 0, WIDTH, HEIGHT)
    GL.glEnable(GL.GL_DEPTH_TEST)
    GL.glClearColor(0.0, 0.0, 0.0, 1.0)
    GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 4)

    projection = projection_from_intrinsics()
    rng = np.random.default_rng(SEED)
    index_count = faces.size
    depth = None

    def render_one():
        direction = rng.normal(size=3)
        eye = direction / np.linalg.norm(direction) * (DISTANCE + rng.uniform(-0.05, 0.05))
        mvp = (projection @ look_at_origin(eye)).astype(np.float32)
        GL.glUniformMatrix4fv(mvp_location, 1, GL.GL_TRUE, mvp)
        GL.glClear(GL.GL_COLOR_BUFFER_BIT | GL.GL_DEPTH_BUFFER_BIT)
        GL.glDrawElements(GL.GL_TRIANGLES, index_count, GL.GL_UNSIGNED_INT, ctypes.c_void_p(0))
        raw = GL.glReadPixels(0, 0, WIDTH, HEIGHT, GL.GL_DEPTH_COMPONENT, GL.GL_FLOAT)
        return np.frombuffer(raw, dtype=np.float32).reshape(HEIGHT, WIDTH)

    render_one()  # warm-up, not timed
    start = time.perf_counter()
    for _ in range(frames):
        depth = render_one()
    seconds = time.perf_counter() - start

    hits = int(np.count_nonzero(depth < 1.0))
    print(f"triangles={len(faces)} last_frame_hit_pixels={hits}", file=sys.stderr)
    fps = frames / seconds if seconds > 0 else 0.0
    print(f"frames={frames} seconds={seconds:.4f} fps={fps:.2f}")
    sys.stdout.flush()

    GL.glDeleteProgram(program)
    GL.glDeleteBuffers(2, [vbo, ebo])
    GL.glDeleteVertexArrays(1, [vao])
    osmesa.OSMesaDestroyContext(ctx)


def main():
    if len(sys.argv) != 3:
        sys.exit(f"usage: {sys.argv[0]} MESH.ply N")
    frames = int(sys.argv[2])
    if frames <= 0:
        sys.exit("N must be a positive integer")
    run(sys.argv[1], frames)


if __name__ == "__main__":
    main()
