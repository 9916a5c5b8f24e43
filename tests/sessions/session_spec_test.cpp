#include "graspscope/sessions/session_spec.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include "graspscope/core/error.hpp"
#include "test_support.hpp"

namespace graspscope::sessions {
namespace {

using testing::ScratchDir;
using testing::write_text;

const char* kScene = "scene:\n  objects:\n    - {mesh: box.stl}\n";

std::string error_of(const std::string& text) {
  ScratchDir dir;
  write_text(dir / "s.yaml", text);
  try {
    read_session_file(dir / "s.yaml");
  } catch (const Error& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    EXPECT_NE(what.find("s.yaml"), std::string::npos) << "names the file: " << what;
    return what;
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

void expect_error(const std::string& text, const std::string& fragment) {
  const std::string what = error_of(text);
  EXPECT_NE(what.find(fragment), std::string::npos) << what << "\n  expected: " << fragment;
}

TEST(SessionSpec, AFileWithOnlyASceneTakesEveryDefault) {
  ScratchDir dir;
  write_text(dir / "s.yaml", kScene);
  const SessionSpec spec = read_session_file(dir / "s.yaml");
  EXPECT_EQ(spec.cem.seeds, 200);
  EXPECT_EQ(spec.cem.samples, 50);
  EXPECT_EQ(spec.cem.iterations, 3);
  EXPECT_DOUBLE_EQ(spec.cem.elite_fraction, 0.25);
  EXPECT_DOUBLE_EQ(spec.cem.component_fraction, 0.4);
  EXPECT_DOUBLE_EQ(spec.cem.mixture.reg_covar, 0.01);
  EXPECT_EQ(spec.scorer.kind, ScorerKind::kAnalytic);
  EXPECT_EQ(spec.scene.objects.at(0).mesh, dir / "box.stl");  // relative to the file
  EXPECT_EQ(spec.scene.camera.intrinsics.width, 640);
}

TEST(SessionSpec, ReadsEveryKindOfValue) {
  ScratchDir dir;
  write_text(dir / "s.yaml",
             "seed: 12\n"
             "scene:\n  camera: {height: 0.5, image_width: 320, image_height: 240, fx: 300}\n"
             "  objects:\n    - {mesh: box.stl, rotation_deg: 90, offset: [0.1, -0.2]}\n"
             "  noise: {enabled: true, gp_sigma: 0.002}\n"
             "gripper: {max_opening: 0.08}\n"
             "sampler: {normals: curvature}\n"
             "scorer:\n  analytic: {bins: [0.001, 0.002], grasp_sigma_r: 0.02}\n"
             "cem: {seeds: 20, outlier_guard: {enabled: true, radius: 5}}\n"
             "grasp_function: {angles: 0, angle_deg: 45}\n"
             "outputs: {formats: [png, svg, pdf], dpi: 300}\n");
  const SessionSpec s = read_session_file(dir / "s.yaml");
  EXPECT_EQ(s.seed, 12u);
  EXPECT_DOUBLE_EQ(s.scene.camera.height, 0.5);
  EXPECT_EQ(s.scene.camera.intrinsics.width, 320);
  EXPECT_EQ(s.scene.camera.intrinsics.height, 240);
  EXPECT_DOUBLE_EQ(s.scene.camera.intrinsics.fx, 300);
  EXPECT_NEAR(s.scene.objects[0].rotation, std::numbers::pi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(s.scene.objects[0].offset.y(), -0.2);
  EXPECT_TRUE(s.noise);
  EXPECT_DOUBLE_EQ(s.depth_noise.gp_sigma, 0.002);
  EXPECT_DOUBLE_EQ(s.gripper.max_opening, 0.08);
  EXPECT_DOUBLE_EQ(s.scorer.analytic.gripper.max_opening, 0.08);
  EXPECT_EQ(s.sampler.antipodal.normals, NormalEstimate::kCurvature);
  EXPECT_EQ(s.scorer.analytic.bins.edges, (std::vector<double>{0.001, 0.002}));
  EXPECT_DOUBLE_EQ(s.scorer.analytic.uncertainty.grasp_rotation_sigma, 0.02);
  EXPECT_EQ(s.cem.seeds, 20);
  EXPECT_TRUE(s.cem.outlier_guard.enabled);
  EXPECT_DOUBLE_EQ(s.cem.outlier_guard.radius, 5);
  EXPECT_EQ(s.grasp_function.angles, 0);
  EXPECT_NEAR(s.grasp_function.angle, std::numbers::pi / 4, 1e-15);
  EXPECT_EQ(s.outputs.formats, (std::vector<std::string>{"png", "svg", "pdf"}));
  EXPECT_EQ(s.outputs.dpi, 300);
  EXPECT_FALSE(s.compare);
}

TEST(SessionSpec, ACompareSectionIsASecondScorer) {
  ScratchDir dir;
  write_text(dir / "s.yaml", std::string(kScene) +
                                 "scorer: {name: robust}\n"
                                 "compare: {enabled: true, name: nominal, analytic: {samples: 1, "
                                 "grasp_sigma_t: 0, object_sigma_t: 0}}\n"
                                 "gripper: {max_opening: 0.07}\n");
  const SessionSpec s = read_session_file(dir / "s.yaml");
  EXPECT_TRUE(s.compare);
  EXPECT_EQ(s.scorer.display_name(), "robust");
  EXPECT_EQ(s.compare_scorer.display_name(), "nominal");
  EXPECT_EQ(s.compare_scorer.analytic.uncertainty.samples, 1);
  EXPECT_EQ(s.compare_scorer.analytic.uncertainty.grasp_translation_sigma, 0.0);
  EXPECT_EQ(s.scorer.analytic.uncertainty.samples, 25);
  EXPECT_DOUBLE_EQ(s.compare_scorer.analytic.gripper.max_opening, 0.07);
  ScorerSpec unnamed;
  unnamed.kind = ScorerKind::kOnnx;
  EXPECT_EQ(unnamed.display_name(), "onnx");
}

TEST(SessionSpec, TheDefaultsFileReadsBackAsTheDefaults) {
  ScratchDir dir;
  write_text(dir / "defaults.yaml", session_defaults_yaml());
  const SessionSpec read = read_session_file(dir / "defaults.yaml");
  SessionSpec expected;
  ObjectSpec object;
  object.mesh = dir / "meshes/box.obj";
  expected.scene.objects = {object};
  EXPECT_EQ(session_json(read), session_json(expected));
  // Every key carries its comment: the unit and range, or what it is.
  for (const std::string key : {"reg_covar:", "elite_fraction:", "rotation_deg:", "kind:"}) {
    const auto at = session_defaults_yaml().find(key);
    ASSERT_NE(at, std::string::npos) << key;
    const std::string line =
        session_defaults_yaml().substr(at, session_defaults_yaml().find('\n', at) - at);
    EXPECT_NE(line.find('#'), std::string::npos) << line;
  }
}

TEST(SessionSpec, TheResolvedSessionReadsBackAsItself) {
  ScratchDir dir;
  write_text(dir / "s.yaml",
             "scene:\n  objects:\n    - {name: 'it''s', mesh: box.stl, rotation_deg: 33.3, "
             "offset: [0.01, 0.02]}\n  camera: {fx: 512.25}\n"
             "scorer: {kind: onnx, onnx: {model: net.onnx, image_mean: 0.6}}\n"
             "cem: {reg_covar: 0.00001}\n");
  const SessionSpec first = read_session_file(dir / "s.yaml");
  write_text(dir / "again.yaml", session_yaml(first));
  const SessionSpec second = read_session_file(dir / "again.yaml");
  EXPECT_EQ(session_json(first), session_json(second));
  EXPECT_EQ(second.scorer.model, dir / "net.onnx");
  EXPECT_EQ(second.scene.objects[0].name, "it's");
  EXPECT_DOUBLE_EQ(second.cem.mixture.reg_covar, 1e-5);
}

TEST(SessionSpec, SceneOnlyYamlHoldsJustTheScene) {
  ScratchDir dir;
  write_text(dir / "s.yaml", kScene);
  const std::string text = session_yaml(read_session_file(dir / "s.yaml"), true);
  EXPECT_EQ(text.rfind("scene:\n", 0), 0u) << text;
  EXPECT_EQ(text.find("cem:"), std::string::npos) << text;
  EXPECT_EQ(text.find("seed:"), std::string::npos) << text;
}

TEST(SessionSpec, TheCameraNamesTheRendererBackEnd) {
  ScratchDir dir;
  write_text(dir / "s.yaml", kScene);
  EXPECT_EQ(read_session_file(dir / "s.yaml").scene.camera.backend, render::RenderBackend::kAuto);
  write_text(dir / "s.yaml", std::string(kScene) + "  camera: {backend: raycast}\n");
  const SessionSpec spec = read_session_file(dir / "s.yaml");
  EXPECT_EQ(spec.scene.camera.backend, render::RenderBackend::kRayCast);
  write_text(dir / "again.yaml", session_yaml(spec));
  EXPECT_EQ(read_session_file(dir / "again.yaml").scene.camera.backend,
            render::RenderBackend::kRayCast);
  expect_error(std::string(kScene) + "  camera: {backend: vulkan}\n",
               "scene.camera.backend: 'vulkan' is not one of auto, osmesa, egl, raycast");
}

TEST(SessionSpec, BrokenFilesNameTheLineTheKeyAndWhatWasExpected) {
  const std::string scene = kScene;
  expect_error("cem: {seeds: 3}\n", "scene: missing: the file needs a 'scene:' section");
  expect_error(scene + "cem:\n  sedes: 3\n",
               "s.yaml:5: cem.sedes: unknown key (did you mean 'seeds'?)");
  expect_error(scene + "cme: {seeds: 3}\n", "cme: unknown key (did you mean 'cem'?)");
  expect_error(scene + "cem: {zzzzzzzz: 3}\n",
               "cem.zzzzzzzz: unknown key (expected one of: seeds,");
  expect_error(scene + "cem:\n  seeds: many\n",
               "s.yaml:5: cem.seeds: expected an integer in [1, 100000], found 'many'");
  expect_error(scene + "cem: {seeds: 2.5}\n", "cem.seeds: expected an integer");
  expect_error(scene + "cem: {elite_fraction: 1.5}\n",
               "cem.elite_fraction: '1.5' is out of range: expected a number in (0, 1]");
  expect_error(scene + "cem: {reg_covar: .nan}\n", "cem.reg_covar: '.nan' is out of range");
  expect_error(scene + "cem: 3\n", "cem: expected a mapping, found '3'");
  expect_error(scene + "scorer: {kind: onnxx}\n",
               "scorer.kind: 'onnxx' is not one of analytic, onnx, predictions (did you mean "
               "'onnx'?)");
  expect_error(scene + "scorer: {kind: onnx}\n",
               "scorer.onnx.model: required when scorer.kind is onnx");
  expect_error(scene + "scorer: {kind: predictions, predictions: {file: p.npy}}\n",
               "sampler.grasps: required when scorer.kind is predictions");
  expect_error(scene +
                   "scorer: {kind: predictions, predictions: {file: p.npy}}\n"
                   "sampler: {grasps: g.json}\n",
               "cem.iterations: must be 0 when scorer.kind is predictions");
  expect_error(scene + "sampler: {min_depth_offset: 0.05, max_depth_offset: 0.01}\n",
               "sampler.min_depth_offset: must not exceed sampler.max_depth_offset");
  expect_error(scene + "scorer:\n  analytic:\n    bins: [0.002, 0.001]\n",
               "scorer.analytic.bins: values must ascend");
  expect_error(scene + "outputs: {formats: [png, jpg]}\n",
               "outputs.formats[1]: 'jpg' is not one of png, svg, pdf");
  expect_error(scene + "outputs: {formats: []}\n",
               "outputs.formats: expected a list of at least one");
  expect_error(scene + "grasp_function: {include_off_object: maybe}\n",
               "grasp_function.include_off_object: expected true or false, found 'maybe'");
  expect_error("scene:\n  objects:\n    - {name: a}\n", "s.yaml:3: scene.objects[0].mesh: missing");
  expect_error("scene:\n  objects:\n    - {mesh: box.stl, stable_pos: 1}\n",
               "scene.objects[0].stable_pos: unknown key (did you mean 'stable_pose'?)");
  expect_error("scene:\n  objects: {mesh: box.stl}\n",
               "scene.objects: expected a list of at least one object");
  expect_error("seed: -1\n" + scene, "seed: expected a non-negative integer, found '-1'");
  expect_error("scene: [unclosed\n", "invalid YAML");
}

}  // namespace
}  // namespace graspscope::sessions
