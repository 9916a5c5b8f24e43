// A run that fails on good input (no renderer module, no OpenGL context) exits 1 with one line
// on stderr, told apart from bad input (exit 2).
#include <gtest/gtest.h>

#include <algorithm>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"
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

// The build tree's module is found beside the render library, so the case needs a tree of its
// own: an installed one, less the module.
TEST(RunFailure, MissingRendererModuleExitsOne) {
  ScratchDir dir;
  const auto prefix = dir / "prefix";
  const auto install = testing::run_command("cmake --install " + quoted(GRASPSCOPE_BUILD_DIR) +
                                            " --prefix " + quoted(prefix));
  ASSERT_EQ(install.exit_code, 0) << install.err;
  ASSERT_TRUE(std::filesystem::remove(prefix / "lib/libgraspscope_osmesa.so"));
  render::write_mesh(render::make_box({0.03, 0.04, 0.05}), dir / "box.stl");
  const auto run = testing::run_command(quoted(prefix / "bin/graspscope") + " render " +
                                        quoted(dir / "box.stl") + " --out " + quoted(dir / "out"));
  expect_one_line_failure(run, "graspscope: failed: renderer: cannot load the OSMesa back end (");
  EXPECT_NE(run.err.find("libgraspscope_osmesa.so"), std::string::npos) << run.err;
}

// Mesa's own setting caps the OpenGL version it offers below the 3.3 core context the renderer
// asks for, as an old or broken Mesa would.
TEST(RunFailure, NoOpenGlContextExitsOne) {
  ScratchDir dir;
  render::write_mesh(render::make_box({0.03, 0.04, 0.05}), dir / "box.stl");
  const auto run =
      testing::run_command("MESA_GL_VERSION_OVERRIDE=2.1 " + quoted(GRASPSCOPE_BINARY) +
                           " render " + quoted(dir / "box.stl") + " --out " + quoted(dir / "out"));
  expect_one_line_failure(
      run, "graspscope: failed: renderer: OSMesa could not create an OpenGL 3.3 core context\n");
}

}  // namespace
}  // namespace graspscope
