#include "session_fields.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDegree = std::numbers::pi / 180.0;

const char* unit_words(const char* unit) {
  const std::string u = unit;
  if (u == "m") return "metres";
  if (u == "px") return "pixels";
  if (u == "deg") return "degrees";
  if (u == "rad") return "radians";
  return "";
}

std::string number_text(double v) {
  std::string s = std::to_string(v);
  s.erase(s.find_last_not_of('0') + 1);
  if (!s.empty() && s.back() == '.') s.pop_back();
  return s;
}

// Radians stored, degrees in the file. The degrees a file gave come back as given: the shortest
// of 12 significant digits that gives the same radians.
void visit_degrees(OptionVisitor& v, const char* key, double& radians, NumberRule rule) {
  rule.unit = "deg";
  double degrees = radians / kDegree;
  char text[32];
  std::snprintf(text, sizeof text, "%.12g", degrees);
  if (const double rounded = std::strtod(text, nullptr); rounded * kDegree == radians)
    degrees = rounded;
  v.number(key, degrees, rule);
  radians = degrees * kDegree;
}

std::string layout_name(ImageLayout layout) {
  return layout == ImageLayout::kNhwc ? "nhwc" : "nchw";
}

std::string normals_name(NormalEstimate n) {
  switch (n) {
    case NormalEstimate::kSmoothedGradient:
      return "smoothed";
    case NormalEstimate::kCurvature:
      return "curvature";
    case NormalEstimate::kImageGradient:
      break;
  }
  return "gradient";
}

NormalEstimate parse_normals(const std::string& name) {
  if (name == "smoothed") return NormalEstimate::kSmoothedGradient;
  if (name == "curvature") return NormalEstimate::kCurvature;
  return NormalEstimate::kImageGradient;
}

ScorerKind parse_scorer_kind(const std::string& name) {
  if (name == "onnx") return ScorerKind::kOnnx;
  if (name == "predictions") return ScorerKind::kPredictions;
  return ScorerKind::kAnalytic;
}

void visit_object(OptionVisitor& v, ObjectSpec& o) {
  v.text("name", o.name, "a name for figures and reports (default: the mesh file's stem)");
  v.path("mesh", o.mesh, true, "the mesh file: .obj .stl .ply .off .dae .glb ... (required)");
  v.number("scale", o.load.scale,
           {"multiply the mesh's coordinates by this (0.001 for millimetres)", "", 0, kInf, true});
  double fit = o.load.fit_size.value_or(0.0);
  v.number("fit_size", fit,
           {"scale so the largest bounding-box extent is this; 0: keep `scale`", "m", 0, kInf});
  o.load.fit_size = fit > 0 ? std::optional<double>(fit) : std::nullopt;
  v.integer("stable_pose", o.stable_pose,
            {"resting pose, by probability (0 = likeliest; `render` lists them)", "", 0, 1e6});
  v.flag("as_modelled", o.as_modelled,
         "rest the mesh as modelled, its lowest point on the table, instead of in a stable pose "
         "(its stable poses are then not computed)");
  visit_degrees(v, "rotation_deg", o.rotation, {"rotation about the table normal", "", -360, 360});
  std::vector<double> offset = {o.offset.x(), o.offset.y()};
  v.numbers("offset", offset, 2, false, {"[x, y] on the table from its centre", "m", -10, 10});
  o.offset = {offset[0], offset[1]};
}

void visit_scene(SessionSpec& s, OptionVisitor& v) {
  v.objects("objects", s.scene.objects, "the objects on the table (at least one)",
            [&v](ObjectSpec& o) { visit_object(v, o); });
  v.flag("table", s.scene.table, "a table plane under the objects");
  v.section("camera", "a pinhole camera looking straight down at the table",
            [&] { visit_camera(v, s.scene.camera); });
  v.section("noise", "Dex-Net 2.0's depth-camera noise on the rendered depth", [&] {
    auto& n = s.depth_noise;
    v.flag("enabled", s.noise, "apply the noise");
    v.number("gamma_shape", n.gamma_shape,
             {"shape of the multiplicative Gamma factor", "", 0, kInf, true});
    v.number("gamma_scale", n.gamma_scale,
             {"scale of the Gamma factor (mean = shape x scale)", "", 0, kInf, true});
    v.number("gp_sigma", n.gp_sigma, {"deviation of the correlated noise", "m", 0, 1});
    v.number("gp_rescale", n.gp_rescale,
             {"the correlated noise's grid is this many times coarser", "", 1, 1000});
    v.number("gp_probability", n.gp_probability,
             {"share of images given the correlated noise", "", 0, 1});
  });
}

void visit_sampler(SessionSpec& s, OptionVisitor& v) {
  v.path("grasps", s.sampler.grasps, false,
         "seeds from this grasps.json (as `sample` writes it) instead of sampling");
  v.flag("on_mask", s.sampler.on_mask, "sample only edges on the objects' mask");
  std::string kind = sampler_kind_name(s.sampler.kind);
  v.choice("kind", kind, {"antipodal", "uniform"},
           "antipodal: gqcnn's sampler, the keys below; uniform: grasps spread over the image, "
           "on and off the objects (sampler.uniform)");
  s.sampler.kind = parse_sampler_kind(kind, "sampler.kind");
  visit_antipodal_sampler(v, s.sampler.antipodal);
  v.section("uniform", "the uniform sampler: a grid of centres, or cem.seeds random ones",
            [&] { visit_uniform_sampler(v, s.sampler.uniform); });
}

void visit_scorer(ScorerSpec& sc, OptionVisitor& v) {
  v.text("name", sc.name, "its name in figures and reports (default: the kind)");
  std::string kind = scorer_kind_name(sc.kind);
  v.choice("kind", kind, {"analytic", "onnx", "predictions"},
           "analytic robust Ferrari-Canny on the meshes, an ONNX network on the depth crops, or "
           "a predictions file matched by grasp id");
  sc.kind = parse_scorer_kind(kind);
  v.section("analytic", "the robust Ferrari-Canny metric binned into classes", [&] {
    visit_ferrari_canny(v, sc.analytic.metric);
    visit_pose_uncertainty(v, sc.analytic.uncertainty);
    visit_metric_bins(v, sc.analytic.bins);
  });
  v.section("onnx", "a network on 32 x 32 aligned depth crops", [&] {
    v.path("model", sc.model, false, "the .onnx file (required for kind onnx)");
    visit_network(v, sc.network);
  });
  v.section("predictions", "a model's outputs for the seeds, matched by grasp id", [&] {
    v.path("file", sc.predictions, false,
           "N x K .npy (row = grasp id) or .csv with an id column (required for kind "
           "predictions)");
    std::string outputs = model_outputs_name(sc.prediction_outputs);
    v.choice("outputs", outputs, {"logits", "probabilities"},
             "logits (soft-max applied) or probabilities");
    sc.prediction_outputs = parse_model_outputs(outputs, "scorer.predictions.outputs");
  });
}

void visit_cem(SessionSpec& s, OptionVisitor& v) {
  auto& c = s.cem;
  v.integer("seeds", c.seeds, {"M antipodal seeds", "", 1, 100000});
  v.integer("samples", c.samples,
            {"candidates drawn from the mixture per iteration", "", 1, 100000});
  v.integer("iterations", c.iterations, {"I: mixture fits (0: score the seeds only)", "", 0, 100});
  v.number("elite_fraction", c.elite_fraction,
           {"the best ceil(fraction x candidates) refit the mixture", "", 0, 1, true});
  v.number("component_fraction", c.component_fraction,
           {"ceil(fraction x elites) mixture components", "", 0, 1, true});
  v.number("reg_covar", c.mixture.reg_covar,
           {"added to each covariance's diagonal (standardised features)", "", 0, 1e3});
  v.integer("em_iterations", c.mixture.max_iterations, {"EM iterations at most", "", 1, 100000});
  v.number("em_tolerance", c.mixture.tolerance,
           {"EM stops when the mean log-likelihood gains less", "", 0, 1e3, true});
  v.integer("max_resamples", c.max_resamples,
            {"draws per candidate until its centre is in the image and on the mask", "", 1, 1e6});
  v.section(
      "outlier_guard", "drop elites without a local consensus before fitting (thesis Figure 5.6b)",
      [&] {
        auto& g = c.outlier_guard;
        v.flag("enabled", g.enabled, "apply the guard");
        v.number("radius", g.radius, {"neighbourhood of an elite's centre", "px", 0, 1e4, true});
        v.integer("min_support", g.min_support,
                  {"other elites needed in that neighbourhood", "", 1, 1000});
      });
}

void visit_grasp_function(SessionSpec& s, OptionVisitor& v) {
  auto& g = s.grasp_function;
  v.flag("enabled", g.enabled,
         "compute it: E of the nominal grasp (analytic) or the network's E (onnx) at every centre");
  v.integer("step", g.step, {"pixels between grid centres", "px", 1, 1024});
  v.integer("angles", g.angles,
            {"jaw angles k x 180 / angles per centre, the best kept; 0: angle_deg", "", 0, 180});
  visit_degrees(v, "angle_deg", g.angle, {"the one jaw angle when angles is 0", "", -180, 180});
  v.number("depth_offset", g.depth_offset,
           {"grasp depth below the surface at the centre", "m", -1, 1});
  v.number("sigma", g.sigma,
           {"gripper-pose uncertainty of the smoothing kernel, in the image plane", "m", 0, 1});
  v.flag("include_off_object", g.include_off_object,
         "smooth over grasps off the objects too (false: as the thesis did)");
}

void visit_outputs(SessionSpec& s, OptionVisitor& v) {
  auto& o = s.outputs;
  v.choices("formats", o.formats, {"png", "svg", "pdf"},
            "figure files: PNG always (the report embeds it), SVG and PDF copies when listed");
  v.integer("dpi", o.dpi, {"dots per inch of PNG figures", "", 30, 1200});
  v.choice("quality_cmap", o.quality_cmap,
           {"viridis", "magma", "turbo", "RdYlBu", "RdYlGn", "viridis_r", "magma_r", "turbo_r",
            "RdYlBu_r", "RdYlGn_r"},
           "colour map of expected quality");
  v.flag(
      "frame_files", o.frame_files,
      "also depth.png, color.png, mask.png and the camera files (depth.npy and mask.npy always)");
}

}  // namespace

void visit_camera(OptionVisitor& v, CameraSpec& c) {
  auto& k = c.intrinsics;
  v.number("height", c.height, {"camera above the table", "m", 0, 100, true});
  v.integer("image_width", k.width, {"image width", "px", 8, 8192});
  v.integer("image_height", k.height, {"image height", "px", 8, 8192});
  v.number("fx", k.fx, {"focal length along x", "px", 0, 1e6, true});
  v.number("fy", k.fy, {"focal length along y", "px", 0, 1e6, true});
  v.number("cx", k.cx, {"principal point x", "px", -1e6, 1e6});
  v.number("cy", k.cy, {"principal point y", "px", -1e6, 1e6});
  visit_render_backend(v, c.backend);
}

void visit_render_backend(OptionVisitor& v, render::RenderBackend& backend) {
  std::string name = render::render_backend_name(backend);
  v.choice("backend", name, render::render_backend_names(),
           "the renderer: auto (EGL, else OSMesa, else raycast), egl, osmesa, raycast (no GL)");
  backend = render::parse_render_backend(name, "scene.camera.backend");
}

void visit_gripper(OptionVisitor& v, Gripper& g) {
  v.number("max_opening", g.max_opening,
           {"opening between the jaws, and the widest grasp", "m", 0, 1, true});
  v.number("jaw_width", g.jaw_width, {"each jaw's thickness along the jaw axis", "m", 0, 1, true});
  v.number("jaw_length", g.jaw_length, {"each jaw's extent across the jaw axis", "m", 0, 1, true});
  v.number("jaw_depth", g.jaw_depth, {"how far the jaws reach below the palm", "m", 0, 1, true});
}

void visit_antipodal_sampler(OptionVisitor& v, AntipodalSamplerOptions& a) {
  v.number("friction", a.friction,
           {"friction coefficient of the antipodal cone test", "", 0, 10, true});
  v.number("depth_gradient_threshold", a.depth_gradient_threshold,
           {"depth step that makes an edge, per downsampled pixel", "m", 0, 10, true});
  v.number("gaussian_sigma", a.gaussian_sigma, {"smoothing before the gradient", "px", 0, 100});
  v.integer("downsample", a.downsample,
            {"edges found on an image this many times smaller", "", 1, 16});
  v.integer("max_rejection_samples", a.max_rejection_samples,
            {"antipodal pairs drawn before giving up", "", 1, 1e7});
  v.integer("min_distance_from_border", a.min_distance_from_border,
            {"least distance of a grasp centre from the image border", "px", 0, 4096});
  v.number("min_depth_offset", a.min_depth_offset,
           {"grasp depth below the surface at the centre, lower bound", "m", -1, 1});
  v.number("max_depth_offset", a.max_depth_offset, {"... upper bound", "m", -1, 1});
  v.number("min_grasp_distance", a.min_grasp_distance,
           {"least distance between grasps: pixels + angle_distance_weight x radians", "", 0, 1e4});
  v.number("angle_distance_weight", a.angle_distance_weight,
           {"weight of the angle in that distance", "", 0, 1e4});
  v.integer("depth_window", a.depth_window,
            {"half-size of the window for the centre depth", "px", 0, 64});
  std::string normals = normals_name(a.normals);
  v.choice("normals", normals, {"gradient", "smoothed", "curvature"},
           "contact normals: gqcnn's depth gradient, its dominant direction over a Gaussian, or "
           "the principal curvature direction (thesis 6.1)");
  a.normals = parse_normals(normals);
  v.number("normal_sigma", a.normal_sigma,
           {"the Gaussian of the smoothed and curvature normals", "px", 0, 100, true});
  v.flag("inpaint", a.inpaint,
         "fill pixels without a return before edges and normals are found (as gqcnn); contacts "
         "and grasp depths still come from returns only");
}

void visit_uniform_sampler(OptionVisitor& v, UniformSamplerOptions& u) {
  v.flag("grid", u.grid, "a grid of centres, `angles` jaw angles each (false: random ones)");
  v.integer("step", u.step, {"pixels between grid centres", "px", 1, 1024});
  v.integer("angles", u.angles, {"jaw angles k x 180 / angles per grid centre", "", 1, 180});
  v.integer("min_distance_from_border", u.min_distance_from_border,
            {"least distance of a grasp centre from the image border", "px", 0, 4096});
  v.number("depth_offset", u.depth_offset,
           {"grasp depth below the surface at the centre", "m", -1, 1});
  v.integer("depth_window", u.depth_window,
            {"half-size of the window for the centre depth", "px", 0, 64});
}

void visit_ferrari_canny(OptionVisitor& v, FerrariCannyParams& m) {
  v.number("friction", m.friction, {"Coulomb friction coefficient", "", 0, 10});
  v.integer("cone_facets", m.cone_facets, {"edges of each friction cone", "", 3, 30});
  v.flag("soft_fingers", m.soft_fingers, "torsion about each contact normal");
  v.number("finger_radius", m.finger_radius, {"soft contact patch radius", "m", 0, 1, true});
  v.number("torque_scale", m.torque_scale,
           {"torques against forces; 0: 1 / median of the object's bounding box about its "
            "centre of mass",
            "", 0, kInf});
}

void visit_pose_uncertainty(OptionVisitor& v, PoseUncertainty& u) {
  v.integer("samples", u.samples, {"Monte-Carlo perturbations per grasp", "", 1, 100000});
  v.number("grasp_sigma_t", u.grasp_translation_sigma,
           {"gripper translation deviation", "m", 0, 1});
  v.number("grasp_sigma_r", u.grasp_rotation_sigma, {"gripper rotation deviation", "rad", 0, 3.2});
  v.number("object_sigma_t", u.object_translation_sigma,
           {"object translation deviation", "m", 0, 1});
  v.number("object_sigma_r", u.object_rotation_sigma, {"object rotation deviation", "rad", 0, 3.2});
  v.number("friction_sigma", u.friction_sigma, {"friction deviation", "", 0, 10});
}

void visit_metric_bins(OptionVisitor& v, MetricBins& bins) {
  v.numbers("bins", bins.edges, 0, true,
            {"ascending epsilon edges of classes 1..K-1: K - 2 values (the top class is Dex-Net's "
             "positive)",
             "", 0, kInf, true});
}

void visit_network(OptionVisitor& v, NetworkOptions& n) {
  v.text("image_input", n.image_input, "the depth-crop input's name");
  v.text("pose_input", n.pose_input, "the grasp-depth input's name ('' for none)");
  std::string layout = layout_name(n.layout);
  v.choice("layout", layout, {"nchw", "nhwc"}, "crop layout");
  n.layout = layout == "nhwc" ? ImageLayout::kNhwc : ImageLayout::kNchw;
  v.number("image_mean", n.image_mean, {"crops enter as (x - mean) / std", "m", -1e3, 1e3});
  v.number("image_std", n.image_std, {"the crops' normalising deviation", "m", 0, 1e3, true});
  v.number("pose_mean", n.pose_mean, {"depths enter as (x - mean) / std", "m", -1e3, 1e3});
  v.number("pose_std", n.pose_std, {"the depths' normalising deviation", "m", 0, 1e3, true});
  v.integer("batch", n.batch_size, {"grasps per forward pass", "", 1, 65536});
  std::string outputs = model_outputs_name(n.output);
  v.choice("outputs", outputs, {"logits", "probabilities"},
           "logits (soft-max applied) or probabilities");
  n.output = parse_model_outputs(outputs, "outputs");
}

std::string NumberRule::expected(bool integer) const {
  std::string words = unit_words(unit);
  std::string what = integer ? "an integer" : "a number";
  if (!words.empty()) what.append(" of ").append(words);
  const bool has_lo = std::isfinite(lo), has_hi = std::isfinite(hi);
  if (has_lo && has_hi && !lo_open) {
    what.append(" in [").append(number_text(lo)).append(", ").append(number_text(hi)).append("]");
  } else if (has_lo && has_hi) {
    what.append(" in (").append(number_text(lo)).append(", ").append(number_text(hi)).append("]");
  } else if (has_lo) {
    what.append(lo_open ? " > " : " >= ").append(number_text(lo));
  }
  return what;
}

bool NumberRule::admits(double value) const {
  if (!std::isfinite(value)) return false;
  if (lo_open ? value <= lo : value < lo) return false;
  return value <= hi;
}

const char* scorer_kind_name(ScorerKind kind) {
  switch (kind) {
    case ScorerKind::kOnnx:
      return "onnx";
    case ScorerKind::kPredictions:
      return "predictions";
    case ScorerKind::kAnalytic:
      break;
  }
  return "analytic";
}

void visit_session(SessionSpec& s, OptionVisitor& v) {
  v.seed("seed", s.seed, "seed of every random draw (`run --seed` overrides it)");
  v.section("scene", "objects on a table seen by a camera (required)", [&] { visit_scene(s, v); });
  v.section("gripper", "the parallel-jaw gripper", [&] { visit_gripper(v, s.gripper); });
  v.section("sampler", "gqcnn's antipodal depth-image sampler (Dex-Net 2.0 settings)",
            [&] { visit_sampler(s, v); });
  v.section("scorer", "what gives each grasp its quality distribution",
            [&] { visit_scorer(s.scorer, v); });
  s.scorer.analytic.gripper = s.gripper;
  v.section("compare",
            "a second scorer through the CEM from the same seeds, drawn beside the first "
            "(thesis Figures 5.7, 5.8); the keys of scorer",
            [&] {
              v.flag("enabled", s.compare, "run it");
              visit_scorer(s.compare_scorer, v);
            });
  s.compare_scorer.analytic.gripper = s.gripper;
  v.section("cem", "the cross-entropy method (thesis Algorithm 1)", [&] { visit_cem(s, v); });
  v.section("grasp_function", "expected quality over image positions (thesis Figure 3.5)",
            [&] { visit_grasp_function(s, v); });
  v.section("outputs", "figures and files", [&] { visit_outputs(s, v); });
}

namespace {

// A scorer's required files, and what a predictions file cannot do.
template <typename Fail>
void check_scorer(const SessionSpec& s, const ScorerSpec& scorer, const std::string& key,
                  const Fail& fail) {
  const std::string file = s.file.empty() ? std::string("session") : s.file.string();
  if (scorer.kind == ScorerKind::kOnnx && scorer.model.empty())
    fail(key + ".onnx.model", "required when " + key + ".kind is onnx");
  if (scorer.kind == ScorerKind::kPredictions) {
    if (scorer.predictions.empty())
      fail(key + ".predictions.file", "required when " + key + ".kind is predictions");
    if (s.sampler.grasps.empty())
      fail("sampler.grasps", "required when " + key +
                                 ".kind is predictions: predictions are matched to the seeds of "
                                 "a grasps.json by grasp id");
    if (s.cem.iterations > 0)
      fail("cem.iterations", "must be 0 when " + key +
                                 ".kind is predictions: a predictions file cannot score the "
                                 "candidates the cross-entropy method draws");
  }
  scorer.analytic.bins.validate(file + ": " + key + ".analytic.bins");
  scorer.network.validate(file + ": " + key + ".onnx");
}

}  // namespace

std::string ScorerSpec::display_name() const {
  return name.empty() ? std::string(scorer_kind_name(kind)) : name;
}

void check_session(const SessionSpec& s) {
  const std::string file = s.file.empty() ? std::string("session") : s.file.string();
  auto fail = [&](const std::string& key, const std::string& what) {
    throw Error(std::string(file).append(": ").append(key).append(": ").append(what));
  };
  if (s.scene.objects.empty()) fail("scene.objects", "expected a list of at least one object");
  const auto& a = s.sampler.antipodal;
  if (a.min_depth_offset > a.max_depth_offset)
    fail("sampler.min_depth_offset", "must not exceed sampler.max_depth_offset");
  check_scorer(s, s.scorer, "scorer", fail);
  if (s.compare) check_scorer(s, s.compare_scorer, "compare", fail);
}

}  // namespace graspscope::sessions
