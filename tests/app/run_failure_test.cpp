// A run that fails on good input (no renderer module, no OpenGL context) exits 1 with one line
// on stderr, told apart from bad input (exit 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <utility>
#include <vector>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"
#include "graspscope/render/renderer.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

using testing::quoted;
using testing::ScratchDir;

void expect_one_line_failure(const testing::CommandResult& run, const std::string& start) {
  EXPECT_EQ(run.exit_code, 1) << run.err;
  EXPECT_EQ(run.err.rfind(start, 0), 0u) << run.err;
  EXPECT_EQ(std::count(run.err.begin(), run.err.end(), '\n'), 1) << run.err;
  EXPECT_TRUE(run.err.ends_with("\n")) << run.err;
}

bool built(render::RenderBackend backend) {
  const auto all = render::built_render_backends();
  return std::find(all.begin(), all.end(), backend) != all.end();
}

// The build tree's modules are found beside the render library, so the case needs a tree of its
// own: an installed one, less the OpenGL modules, as on a distribution without OSMesa or EGL.
TEST(RunFailure, MissingRendererModuleExitsOne) {
  ScratchDir dir;
  const auto prefix = dir / "prefix";
  const auto install = testing::run_command("cmake --install " + quoted(GRASPSCOPE_BUILD_DIR) +
                                            " --prefix " + quoted(prefix));
  ASSERT_EQ(install.exit_code, 0) << install.err;
  const std::vector<std::pair<render::RenderBackend, std::string>> modules = {
      {render::RenderBackend::kOsMesa, "OSMesa"}, {render::RenderBackend::kEgl, "EGL"}};
  for (const auto& [backend, label] : modules) {
    if (!built(backend)) continue;
    const std::string name = render::render_backend_name(backend);
    ASSERT_TRUE(std::filesystem::remove(prefix / ("lib/libgraspscope_" + name + ".so")));
  }
  render::write_mesh(render::make_box({0.03, 0.04, 0.05}), dir / "box.stl");
  const std::string render = quoted(prefix / "bin/graspscope") + " render " +
                             quoted(dir / "box.stl") + " --formats npy --out " +
                             quoted(dir / "out");
  for (const auto& [backend, label] : modules) {
    const auto run =
        testing::run_command(render + " --backend " + render::render_backend_name(backend));
    const std::string why =
        built(backend) ? "cannot load the " : "this build of graspscope has no ";
    expect_one_line_failure(run, "graspscope: failed: renderer: " + why + label + " back end");
    if (built(backend)) {
      const std::string file = "libgraspscope_" + render::render_backend_name(backend) + ".so";
      EXPECT_NE(run.err.find(file), std::string::npos) << run.err;
    }
  }
  // auto still renders, without OpenGL.
  const auto automatic = testing::run_command(render + " --json");
  ASSERT_EQ(automatic.exit_code, 0) << automatic.err;
  EXPECT_NE(automatic.out.find("\"renderer\": \"ray cast ("), std::string::npos) << automatic.out;
}

// Mesa's own setting caps the OpenGL version it offers below the 3.3 core context the renderer
// asks for, as an old or broken Mesa would.
TEST(RunFailure, NoOpenGlContextExitsOne) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.04, 0.05}), dir / "box.stl");
  const std::string render = "MESA_GL_VERSION_OVERRIDE=2.1 " + quoted(GRASPSCOPE_BINARY) +
                             " render " + quoted(dir / "box.stl") + " --out " + quoted(dir / "out");
  if (built(render::RenderBackend::kOsMesa)) {
    expect_one_line_failure(
        testing::run_command(render + " --backend osmesa"),
        "graspscope: failed: renderer: OSMesa could not create an OpenGL 3.3 core context\n");
  }
  if (built(render::RenderBackend::kEgl)) {
    expect_one_line_failure(
        testing::run_command(render + " --backend egl"),
        "graspscope: failed: renderer: EGL: eglCreateContext (OpenGL 3.3 core) failed (error ");
  }
}

}  // namespace
}  // namespace graspscope
