// Minimal raw OSMesa render loop: the lower bound for graspscope's OSMesa back end.
//
// Creates a 640x480 core-profile 3.3 OSMesa context, loads a binary little-endian PLY (vertex
// float x,y,z; face list uchar int vertex_indices), uploads it once (VBO + EBO + VAO), then for N
// frames sets a new seeded random look-at camera about 0.7 m from the origin, clears, draws and
// reads the depth buffer back as floats. Only the N-frame loop is timed (one untimed warm-up frame
// compiles llvmpipe's shader variant). Prints "frames=N seconds=S fps=F" on stdout, the renderer
// string and a hit-pixel count of the last frame on stderr.
//
// glibc's malloc is tuned first (see tune_malloc): with the defaults, llvmpipe's per-draw buffers
// are handed back to the kernel after every frame and faulted in again on the next, which costs
// 2.5-5x at 10k-100k triangles. Set BENCH_DEFAULT_MALLOC=1 to measure the untuned loop.
//
// Usage: bench_raw_osmesa MESH.ply N

// libOSMesa (Mesa 22) exports the GL 3.3 entry points itself, so the prototypes are used directly.
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>
#include <malloc.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
// Pinhole intrinsics of a typical 640x480 depth camera.
constexpr double kFx = 525.0;
constexpr double kFy = 525.0;
constexpr double kCx = 319.5;
constexpr double kCy = 239.5;
constexpr double kNear = 0.1;
constexpr double kFar = 2.0;
constexpr double kDistance = 0.7;
constexpr unsigned kSeed = 12345;

struct Mesh {
  std::vector<float> vertices;         // x, y, z per vertex
  std::vector<std::uint32_t> indices;  // three per triangle
};

using Mat4 = std::array<float, 16>;  // column-major, as OpenGL takes it

// Reads the one PLY flavour the benchmark meshes use; polygons are fanned into triangles.
Mesh read_binary_ply(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open " + path);
  std::string line;
  std::getline(in, line);
  if (line != "ply") throw std::runtime_error(path + ": not a PLY file");
  std::size_t vertex_count = 0;
  std::size_t face_count = 0;
  std::vector<std::string> vertex_props;
  std::string current;
  bool face_list_ok = false;
  bool binary_le = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "format") {
      std::string fmt;
      words >> fmt;
      binary_le = fmt == "binary_little_endian";
    } else if (key == "element") {
      std::size_t count = 0;
      words >> current >> count;
      if (current == "vertex") {
        vertex_count = count;
      } else if (current == "face") {
        face_count = count;
      } else if (count != 0) {
        throw std::runtime_error(path + ": unsupported element " + current);
      }
    } else if (key == "property") {
      std::string type;
      words >> type;
      if (current == "vertex") {
        std::string name;
        words >> name;
        if (type != "float") throw std::runtime_error(path + ": vertex property not float");
        vertex_props.push_back(name);
      } else if (current == "face") {
        std::string count_type, index_type, name;
        words >> count_type >> index_type >> name;
        face_list_ok = type == "list" && count_type == "uchar" && index_type == "int";
      }
    } else if (key == "end_header") {
      break;
    }
  }
  if (!binary_le) throw std::runtime_error(path + ": not binary_little_endian");
  if (vertex_props != std::vector<std::string>{"x", "y", "z"} || !face_list_ok) {
    throw std::runtime_error(path + ": expected float x,y,z and list uchar int vertex_indices");
  }
  Mesh mesh;
  mesh.vertices.resize(vertex_count * 3);
  in.read(reinterpret_cast<char*>(mesh.vertices.data()),
          static_cast<std::streamsize>(mesh.vertices.size() * sizeof(float)));
  mesh.indices.reserve(face_count * 3);
  for (std::size_t f = 0; f < face_count && in; ++f) {
    std::uint8_t n = 0;
    in.read(reinterpret_cast<char*>(&n), 1);
    std::vector<std::int32_t> poly(n);
    in.read(reinterpret_cast<char*>(poly.data()), static_cast<std::streamsize>(n * 4));
    for (int k = 1; k + 1 < n; ++k) {
      for (std::int32_t idx : {poly[0], poly[k], poly[k + 1]}) {
        if (idx < 0 || static_cast<std::size_t>(idx) >= vertex_count) {
          throw std::runtime_error(path + ": vertex index out of range");
        }
        mesh.indices.push_back(static_cast<std::uint32_t>(idx));
      }
    }
  }
  if (!in) throw std::runtime_error(path + ": file is truncated");
  return mesh;
}

// OpenGL projection whose pixels agree with the intrinsics (pixel centres at +0.5, y up).
Mat4 projection_from_intrinsics() {
  Mat4 p{};
  p[0] = static_cast<float>(2.0 * kFx / kWidth);
  p[5] = static_cast<float>(2.0 * kFy / kHeight);
  p[8] = static_cast<float>(1.0 - 2.0 * (kCx + 0.5) / kWidth);
  p[9] = static_cast<float>(2.0 * (kCy + 0.5) / kHeight - 1.0);
  p[10] = static_cast<float>(-(kFar + kNear) / (kFar - kNear));
  p[11] = -1.0f;
  p[14] = static_cast<float>(-2.0 * kFar * kNear / (kFar - kNear));
  return p;
}

// World-to-camera matrix of a camera at eye looking at the origin.
Mat4 look_at_origin(const std::array<double, 3>& eye) {
  auto normalize = [](std::array<double, 3> v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    return std::array<double, 3>{v[0] / n, v[1] / n, v[2] / n};
  };
  auto cross = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return std::array<double, 3>{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                                 a[0] * b[1] - a[1] * b[0]};
  };
  const auto fwd = normalize({-eye[0], -eye[1], -eye[2]});
  std::array<double, 3> up{0.0, 0.0, 1.0};
  if (std::abs(fwd[2]) > 0.99) up = {0.0, 1.0, 0.0};
  const auto right = normalize(cross(fwd, up));
  const auto true_up = cross(right, fwd);
  const auto dot = [](const std::array<double, 3>& a, const std::array<double, 3>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
  };
  Mat4 v{};
  for (int i = 0; i < 3; ++i) {
    v[i * 4 + 0] = static_cast<float>(right[i]);
    v[i * 4 + 1] = static_cast<float>(true_up[i]);
    v[i * 4 + 2] = static_cast<float>(-fwd[i]);
  }
  v[12] = static_cast<float>(-dot(right, eye));
  v[13] = static_cast<float>(-dot(true_up, eye));
  v[14] = static_cast<float>(dot(fwd, eye));
  v[15] = 1.0f;
  return v;
}

Mat4 multiply(const Mat4& a, const Mat4& b) {
  Mat4 c{};
  for (int col = 0; col < 4; ++col) {
    for (int row = 0; row < 4; ++row) {
      float s = 0.0f;
      for (int k = 0; k < 4; ++k) s += a[k * 4 + row] * b[col * 4 + k];
      c[col * 4 + row] = s;
    }
  }
  return c;
}

GLuint compile_shader(GLenum type, const char* source) {
  const GLuint shader = glCreateShader(type);
  glShaderSource(shader, 1, &source, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    std::array<char, 2048> log{};
    glGetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    throw std::runtime_error(std::string("shader compile failed: ") + log.data());
  }
  return shader;
}

GLuint build_program() {
  constexpr const char* kVertex = R"(#version 330 core
layout(location = 0) in vec3 position;
uniform mat4 mvp;
void main() { gl_Position = mvp * vec4(position, 1.0); }
)";
  constexpr const char* kFragment = R"(#version 330 core
out vec4 color;
void main() { color = vec4(1.0); }
)";
  const GLuint program = glCreateProgram();
  glAttachShader(program, compile_shader(GL_VERTEX_SHADER, kVertex));
  glAttachShader(program, compile_shader(GL_FRAGMENT_SHADER, kFragment));
  glLinkProgram(program);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) throw std::runtime_error("shader link failed");
  return program;
}

// Keeps freed heap memory in the process: no trimming of the heap top below 256 MiB, and blocks up
// to 64 MiB served from the heap rather than by mmap/munmap. Returns false when left at defaults.
bool tune_malloc() {
  const char* opt_out = std::getenv("BENCH_DEFAULT_MALLOC");
  if (opt_out != nullptr && std::strcmp(opt_out, "1") == 0) return false;
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
  return true;
}

int run(const std::string& mesh_path, long frames) {
  const bool malloc_tuned = tune_malloc();
  const Mesh mesh = read_binary_ply(mesh_path);

  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_ACCUM_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx == nullptr) throw std::runtime_error("OSMesaCreateContextAttribs failed");
  std::vector<std::uint8_t> color(static_cast<std::size_t>(kWidth) * kHeight * 4);
  if (!OSMesaMakeCurrent(ctx, color.data(), GL_UNSIGNED_BYTE, kWidth, kHeight)) {
    throw std::runtime_error("OSMesaMakeCurrent failed");
  }
  std::fprintf(stderr, "renderer=%s version=%s malloc=%s\n",
               reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
               reinterpret_cast<const char*>(glGetString(GL_VERSION)),
               malloc_tuned ? "tuned" : "default");

  GLuint vao = 0;
  GLuint buffers[2] = {0, 0};
  glGenVertexArrays(1, &vao);
  glBindVertexArray(vao);
  glGenBuffers(2, buffers);
  glBindBuffer(GL_ARRAY_BUFFER, buffers[0]);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(mesh.vertices.size() * sizeof(float)),
               mesh.vertices.data(), GL_STATIC_DRAW);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, buffers[1]);
  glBufferData(GL_ELEMENT_ARRAY_BUFFER,
               static_cast<GLsizeiptr>(mesh.indices.size() * sizeof(std::uint32_t)),
               mesh.indices.data(), GL_STATIC_DRAW);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);

  const GLuint program = build_program();
  glUseProgram(program);
  const GLint mvp_location = glGetUniformLocation(program, "mvp");
  glViewport(0, 0, kWidth, kHeight);
  glEnable(GL_DEPTH_TEST);
  glClearColor(0.0f, 0.0f, 0.0f, 1.0f);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);

  const Mat4 projection = projection_from_intrinsics();
  std::mt19937_64 rng(kSeed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> jitter(-0.05, 0.05);
  std::vector<float> depth(static_cast<std::size_t>(kWidth) * kHeight);
  const auto index_count = static_cast<GLsizei>(mesh.indices.size());

  auto render_one = [&]() {
    std::array<double, 3> dir{gauss(rng), gauss(rng), gauss(rng)};
    const double n = std::sqrt(dir[0] * dir[0] + dir[1] * dir[1] + dir[2] * dir[2]);
    const double r = kDistance + jitter(rng);
    const Mat4 mvp =
        multiply(projection, look_at_origin({dir[0] / n * r, dir[1] / n * r, dir[2] / n * r}));
    glUniformMatrix4fv(mvp_location, 1, GL_FALSE, mvp.data());
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glDrawElements(GL_TRIANGLES, index_count, GL_UNSIGNED_INT, nullptr);
    glReadPixels(0, 0, kWidth, kHeight, GL_DEPTH_COMPONENT, GL_FLOAT, depth.data());
  };

  render_one();  // warm-up, not timed
  const auto start = std::chrono::steady_clock::now();
  for (long i = 0; i < frames; ++i) render_one();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (const GLenum err = glGetError(); err != GL_NO_ERROR) {
    throw std::runtime_error("GL error " + std::to_string(err));
  }
  long hits = 0;
  for (float d : depth) hits += d < 1.0f ? 1 : 0;
  std::fprintf(stderr, "triangles=%zu last_frame_hit_pixels=%ld\n", mesh.indices.size() / 3, hits);
  std::printf("frames=%ld seconds=%.4f fps=%.2f\n", frames, seconds,
              seconds > 0.0 ? static_cast<double>(frames) / seconds : 0.0);

  glDeleteProgram(program);
  glDeleteBuffers(2, buffers);
  glDeleteVertexArrays(1, &vao);
  OSMesaDestroyContext(ctx);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s MESH.ply N\n", argv[0]);
    return 2;
  }
  const long frames = std::strtol(argv[2], nullptr, 10);
  if (frames <= 0) {
    std::fprintf(stderr, "N must be a positive integer\n");
    return 2;
  }
  try {
    return run(argv[1], frames);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_raw_osmesa: %s\n", e.what());
    return 1;
  }
}
