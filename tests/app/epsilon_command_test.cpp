// graspscope epsilon end to end: grasps on boxes and cylinders against the NumPy/SciPy reference
// computed from the same contacts (scipy.spatial.ConvexHull), and the cases with known answers.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <numeric>

#include "graspscope/render/mesh_io.hpp"
#include "graspscope/render/primitives.hpp"
#include "graspscope/sessions/ferrari_canny.hpp"
#include "test_support.hpp"

namespace graspscope {
namespace {

namespace fs = std::filesystem;
using testing::run_graspscope;
using testing::shell_quote;

nlohmann::json epsilon(const fs::path& mesh, const std::string& arguments) {
  const auto r =
      run_graspscope("epsilon " + shell_quote(mesh.string()) + " " + arguments + " --json");
  EXPECT_EQ(r.exit_code, 0) << arguments << "\n" << r.err;
  return r.exit_code == 0 ? nlohmann::json::parse(r.out) : nlohmann::json();
}

TEST(EpsilonCommand, MatchesScipyFromTheSameContacts) {
  testing::ScratchDir dir;
  render::write_mesh(render::make_box({0.06, 0.04, 0.03}), dir / "box.stl");
  render::write_mesh(render::make_cylinder(0.025, 0.08, 48), dir / "cylinder.ply");
  struct Case {
    fs::path mesh;
    std::string grasp;
  };
  const std::vector<Case> cases = {
      {dir / "box.stl", "--center 0,0.004,0.002 --axis 1,0,0 --width 0.08"},
      {dir / "box.stl", "--center 0.01,0,0.003 --axis 0.2,1,0.1 --width 0.08"},
      {dir / "box.stl", "--center 0,0,0 --axis 0,0.3,1 --width 0.06 --friction 0.4"},
      {dir / "cylinder.ply", "--center 0,0,0.01 --axis 1,0,0 --width 0.07"},
      {dir / "cylinder.ply", "--center 0.004,0.003,-0.02 --axis 0.7,0.7,0 --width 0.07"},
      {dir / "cylinder.ply", "--center 0,0.004,0 --axis 1,0.1,0 --width 0.07 --cone-facets 5"},
  };
  nlohmann::json reference = {{"grasps", nlohmann::json::array()}};
  std::vector<nlohmann::json> results;
  for (const Case& c : cases) {
    const nlohmann::json r = epsilon(c.mesh, c.grasp);
    ASSERT_FALSE(r["contacts"].is_null()) << c.grasp;
    results.push_back(r);
  }
  // One reference call per case: each may have its own friction, facets, torque scale.
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const nlohmann::json& r = results[i];
    const auto& c = r["contacts"];
    const Eigen::Vector3d p1(c[0][0], c[0][1], c[0][2]), p2(c[1][0], c[1][1], c[1][2]);
    const Eigen::Vector3d axis = (p2 - p1).normalized();  // the jaws close along the grasp axis
    const std::string& g = cases[i].grasp;
    const double friction = g.find("--friction 0.4") != std::string::npos ? 0.4 : 0.5;
    const int facets = g.find("--cone-facets 5") != std::string::npos ? 5 : 8;
    nlohmann::json input = {
        {"com", r["center_of_mass"]},
        {"torque_scale", r["torque_scale"]},
        {"friction", friction},
        {"cone_facets", facets},
        {"soft_fingers", true},
        {"finger_radius", 0.005},
        {"grasps",
         {{{"contacts", c},
           {"normals", r["normals"]},
           {"approach", {{axis.x(), axis.y(), axis.z()}, {-axis.x(), -axis.y(), -axis.z()}}}}}}};
    testing::write_text(dir / "contacts.json", input.dump());
    const auto ref = testing::run_command(
        "/usr/bin/python3 " +
        shell_quote((testing::source_dir() / "bench/ferrari_canny_numpy.py").string()) +
        " --contacts " + shell_quote((dir / "contacts.json").string()));
    ASSERT_EQ(ref.exit_code, 0) << ref.err;
    const auto expected = nlohmann::json::parse(ref.out);
    const double e = expected["epsilon"][0];
    EXPECT_GT(e, 0.0) << g;
    EXPECT_NEAR(r["epsilon"].get<double>(), e, 1e-9 + 1e-6 * e) << g;
    EXPECT_EQ(r["force_closure"], expected["force_closure"][0]) << g;
  }
}

TEST(EpsilonCommand, KnownZeroCases) {
  testing::ScratchDir dir;
  render::write_mesh(render::make_box({0.06, 0.04, 0.03}), dir / "box.obj");
  const std::string grasp = "--center 0,0.004,0.002 --axis 1,0,0 --width 0.08";
  const auto beside = epsilon(dir / "box.obj", "--center 0,0.05,0 --axis 1,0,0 --width 0.08");
  EXPECT_EQ(beside["epsilon"], 0.0);
  EXPECT_TRUE(beside["contacts"].is_null());
  EXPECT_EQ(beside["contact_failure"], "missed");
  EXPECT_EQ(epsilon(dir / "box.obj", grasp + " --no-soft-fingers")["epsilon"], 0.0);
  EXPECT_EQ(epsilon(dir / "box.obj", grasp + " --friction 0")["epsilon"], 0.0);
  EXPECT_GT(epsilon(dir / "box.obj", grasp + " --friction 0.01")["epsilon"].get<double>(), 0.0);
  // Millimetre meshes: --scale brings the grasp into metres.
  render::TriangleMesh mm = render::make_box({60, 40, 30});
  render::write_mesh(mm, dir / "box_mm.obj");
  EXPECT_NEAR(epsilon(dir / "box_mm.obj", grasp + " --scale 0.001")["epsilon"].get<double>(),
              epsilon(dir / "box.obj", grasp)["epsilon"].get<double>(), 1e-9);
}

TEST(EpsilonCommand, RobustIsTheMeanOfItsSamplesAndSeeded) {
  testing::ScratchDir dir;
  render::write_mesh(render::make_box({0.06, 0.04, 0.03}), dir / "box.obj");
  const std::string grasp = "--center 0,0.004,0.002 --axis 1,0,0 --width 0.08 --robust 25";
  const auto a = epsilon(dir / "box.obj", grasp + " --seed 3");
  const auto b = epsilon(dir / "box.obj", grasp + " --seed 3");
  const auto c = epsilon(dir / "box.obj", grasp + " --seed 4");
  const std::vector<double> samples = a["robust_samples"];
  ASSERT_EQ(samples.size(), 25u);
  EXPECT_NEAR(a["robust_epsilon"].get<double>(),
              std::accumulate(samples.begin(), samples.end(), 0.0) / 25, 1e-15);
  EXPECT_EQ(a["robust_samples"], b["robust_samples"]);
  EXPECT_NE(a["robust_samples"], c["robust_samples"]);
  // The perturbations run on all cores: one thread and two give the same numbers, bit for bit.
  const auto one = epsilon(dir / "box.obj", grasp + " --seed 3 --threads 1");
  const auto two = epsilon(dir / "box.obj", grasp + " --seed 3 --threads 2");
  EXPECT_EQ(one.dump(), two.dump());
  EXPECT_EQ(one.dump(), a.dump());
  const auto text =
      run_graspscope("epsilon " + shell_quote((dir / "box.obj").string()) + " " + grasp);
  EXPECT_NE(text.out.find("robust_epsilon"), std::string::npos) << text.out;
}

render::TriangleMesh inside_out(render::TriangleMesh mesh) {
  for (auto& t : mesh.triangles) std::swap(t[1], t[2]);
  return mesh;
}

// An inside-out file must not read as a jaw starting inside the object (epsilon 0 everywhere).
TEST(EpsilonCommand, InsideOutMeshesAreTurnedOutwardWithAWarning) {
  testing::ScratchDir dir;
  const render::TriangleMesh box = render::make_box({0.06, 0.04, 0.03});
  render::write_mesh(box, dir / "box.obj");
  render::write_mesh(inside_out(box), dir / "inside_out.obj");
  const std::string grasp = "--center 0,0.004,0.002 --axis 1,0,0 --width 0.08";
  const auto original = epsilon(dir / "box.obj", grasp);
  const auto repaired = epsilon(dir / "inside_out.obj", grasp);
  ASSERT_GT(original["epsilon"].get<double>(), 0.0);
  EXPECT_EQ(repaired["epsilon"], original["epsilon"]);
  EXPECT_EQ(repaired["contacts"], original["contacts"]);
  ASSERT_TRUE(repaired["warnings"].is_array());
  EXPECT_NE(repaired["warnings"].dump().find("wound inward"), std::string::npos)
      << repaired["warnings"];
  const auto text =
      run_graspscope("epsilon " + shell_quote((dir / "inside_out.obj").string()) + " " + grasp);
  EXPECT_EQ(text.exit_code, 0);
  EXPECT_NE(text.err.find("warning: "), std::string::npos) << text.err;
  EXPECT_NE(text.err.find("wound inward"), std::string::npos) << text.err;
}

// The library path: a flipped file, loaded, gives the grasps the original gives.
TEST(EpsilonCommand, FerrariCannyOnLoadedFlippedCopiesEqualsTheOriginal) {
  testing::ScratchDir dir;
  const sessions::FerrariCannyParams params;
  struct Case {
    render::TriangleMesh mesh;
    sessions::JawGrasp grasp;
  };
  const std::vector<Case> cases = {
      {render::make_box({0.06, 0.04, 0.03}), {{0.01, 0.0, 0.003}, {1, 0, 0}, 0.08}},
      {render::make_cylinder(0.025, 0.08, 48), {{0.004, 0.003, -0.02}, {1, 0, 0}, 0.07}},
  };
  for (const Case& c : cases) {
    render::write_mesh(inside_out(c.mesh), dir / "flipped.ply");
    render::write_mesh(c.mesh, dir / "original.ply");  // the same float32 rounding
    const sessions::GraspableObject original(render::load_mesh(dir / "original.ply").mesh);
    const sessions::GraspableObject flipped(render::load_mesh(dir / "flipped.ply").mesh);
    const auto expected = sessions::ferrari_canny(original, c.grasp, params);
    const auto got = sessions::ferrari_canny(flipped, c.grasp, params);
    ASSERT_GT(expected.epsilon, 0.0);
    EXPECT_EQ(got.contacts.failure, sessions::ContactFailure::kNone);
    EXPECT_NEAR(got.epsilon, expected.epsilon, 1e-12);
    EXPECT_EQ(got.force_closure, expected.force_closure);
  }
}

}  // namespace
}  // namespace graspscope

namespace graspscope {
namespace {

// A flag and the session-file key it stands for share one rule: the values a session file
// refuses, the command line refuses, with the same words.
TEST(EpsilonCommand, OptionsFollowTheSessionFilesRules) {
  const std::string box = testing::quoted(testing::source_dir() / "assets/meshes/box.obj");
  const std::string grasp = box + " --center 0,0,0 --axis 1,0,0 --width 0.08";
  for (const auto& [flag, words] : std::vector<std::pair<std::string, std::string>>{
           {"--friction 50", "expected a number in [0, 10], got 50"},
           {"--grasp-sigma-t 5", "expected a number of metres in [0, 1], got 5"},
           {"--cone-facets 2", "expected an integer in [3, 30], got 2"},
           {"--robust 0", "expected an integer in [1, 100000], got 0"}}) {
    const auto r = testing::run_graspscope("epsilon " + grasp + " " + flag);
    EXPECT_EQ(r.exit_code, 2) << flag;
    EXPECT_NE(r.err.find(words), std::string::npos) << flag << ": " << r.err;
  }
  const auto inside = testing::run_graspscope("epsilon " + grasp + " --friction 10 --json");
  EXPECT_EQ(inside.exit_code, 0) << inside.err;
}

}  // namespace
}  // namespace graspscope
