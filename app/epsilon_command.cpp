// graspscope epsilon MESH --center x,y,z --axis x,y,z: the Ferrari-Canny epsilon of one
// parallel-jaw grasp on a mesh (and its robust epsilon with --robust N), its contacts and normals.
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>

#include "commands.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/input_bounds.hpp"
#include "graspscope/render/mesh_io.hpp"
#include "graspscope/sessions/ferrari_canny.hpp"
#include "graspscope/sessions/robust_epsilon.hpp"
#include "schema_options.hpp"
#include "shared_options.hpp"

namespace graspscope::app {
namespace {

struct EpsilonOptions {
  std::string mesh;
  render::MeshLoadOptions load;
  double fit_size = 0.0;
  std::vector<double> center, axis;
  double width = 0.05;
  sessions::FerrariCannyParams metric;
  sessions::PoseUncertainty uncertainty;
  std::uint64_t seed = 0;
  bool robust = false;
  bool json = false;
};

Eigen::Vector3d vector3(const std::vector<double>& v) { return {v[0], v[1], v[2]}; }

nlohmann::json point_json(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

void visit_epsilon(sessions::OptionVisitor& v, EpsilonOptions& o) {
  sessions::visit_ferrari_canny(v, o.metric);
  sessions::visit_pose_uncertainty(v, o.uncertainty);
}

int run(EpsilonOptions& o) {
  if (o.fit_size > 0) o.load.fit_size = o.fit_size;
  o.load.validate("epsilon");
  o.metric.validate("epsilon");
  o.uncertainty.validate("epsilon");
  sessions::JawGrasp grasp;
  grasp.center = vector3(o.center);
  grasp.axis = vector3(o.axis);
  if (!grasp.center.allFinite() || grasp.center.cwiseAbs().maxCoeff() > kMaxMetres)
    throw Error("--center must be three finite numbers of metres within +-1000");
  if (!(o.width <= kMaxMetres)) throw Error("--width must be at most 1000 metres");
  if (!grasp.axis.allFinite() || grasp.axis.norm() < 1e-12)
    throw Error("--axis must be a non-zero direction");
  grasp.axis.normalize();
  grasp.width = o.width;
  const render::LoadedMesh loaded = render::load_mesh(o.mesh, o.load);
  const sessions::GraspableObject object(loaded.mesh);
  std::vector<std::string> warnings = loaded.warnings;
  warnings.insert(warnings.end(), object.warnings().begin(), object.warnings().end());
  const sessions::EpsilonResult result = sessions::ferrari_canny(object, grasp, o.metric);
  std::optional<sessions::RobustEpsilon> robust;
  if (o.robust) {
    RandomStream random(o.seed);
    robust = sessions::robust_ferrari_canny(
        object, grasp, o.metric,
        sessions::sample_perturbations(o.uncertainty, o.metric.friction, random));
  }
  const double torque_scale =
      o.metric.torque_scale > 0 ? o.metric.torque_scale : object.default_torque_scale();

  nlohmann::json contacts = nullptr, normals = nullptr;
  if (result.contacts.contacts) {
    const auto& c = *result.contacts.contacts;
    contacts = {point_json(c[0].point), point_json(c[1].point)};
    normals = {point_json(c[0].normal), point_json(c[1].normal)};
  }
  if (o.json) {
    nlohmann::json report = {
        {"epsilon", result.epsilon},
        {"robust_epsilon", robust ? nlohmann::json(robust->mean) : nlohmann::json(nullptr)},
        {"force_closure", result.force_closure},
        {"contacts", contacts},
        {"normals", normals},
        {"contact_failure", sessions::contact_failure_name(result.contacts.failure)},
        {"center_of_mass", point_json(object.center_of_mass())},
        {"torque_scale", torque_scale}};
    if (robust) report["robust_samples"] = robust->samples;
    for (const auto& w : warnings) report["warnings"].push_back(w);
    std::cout << report.dump(2) << "\n";
    return 0;
  }
  for (const auto& w : warnings) std::cerr << "graspscope: warning: " << w << "\n";
  std::cout << "epsilon " << result.epsilon << "\n";
  if (robust)
    std::cout << "robust_epsilon " << robust->mean << " (" << robust->samples.size()
              << " samples)\n";
  std::cout << "force_closure " << (result.force_closure ? "true" : "false") << "\n";
  if (result.contacts.contacts) {
    for (int i = 0; i < 2; ++i)
      std::cout << "contact " << i + 1 << " " << contacts[i].dump() << " normal "
                << normals[i].dump() << "\n";
  } else {
    std::cout << "contacts none (" << sessions::contact_failure_name(result.contacts.failure)
              << ")\n";
  }
  std::cout << "torque_scale " << torque_scale << "\n";
  return 0;
}

}  // namespace

void add_epsilon_command(CLI::App& app, Action& action) {
  auto options = std::make_shared<EpsilonOptions>();
  CLI::App* cmd = app.add_subcommand(
      "epsilon",
      "The Ferrari-Canny epsilon of one parallel-jaw grasp on MESH: the jaws start --width / 2 "
      "either side of --center along --axis (the mesh's own frame, after --scale, metres) and "
      "close until they touch the surface. Prints epsilon, force closure, contacts and inward "
      "normals; with --robust N also the robust epsilon over N perturbations.");
  cmd->add_option("mesh", options->mesh, "The object's mesh file")->required();
  cmd->add_option("--scale", options->load.scale, "Multiply the mesh coordinates by this factor")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  cmd->add_option("--fit-size", options->fit_size,
                  "Scale the mesh so its largest extent is this many metres")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--center", options->center, "Grasp centre x,y,z, metres")
      ->required()
      ->expected(3)
      ->delimiter(',');
  cmd->add_option("--axis", options->axis, "Jaw axis x,y,z (normalised)")
      ->required()
      ->expected(3)
      ->delimiter(',');
  cmd->add_option("--width", options->width, "Opening between the jaws, metres")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  auto schema = std::make_shared<SchemaOptions>(
      *cmd, std::map<std::string, std::string>{{"samples", "--robust"}});
  schema->declare([&](sessions::OptionVisitor& v) { visit_epsilon(v, *options); });
  CLI::Option* robust = schema->option("samples");
  robust->description("Also the robust epsilon, the mean over this many perturbations. " +
                      robust->get_description());
  add_seed_option(*cmd, options->seed, "Seed of the perturbations");
  add_threads_option(*cmd);
  add_json_flag(*cmd, options->json, "Print the result as JSON");
  cmd->callback([options, schema, robust, &action] {
    schema->apply([&](sessions::OptionVisitor& v) { visit_epsilon(v, *options); });
    options->robust = robust->count() > 0;
    action = [options] { return run(*options); };
  });
}

}  // namespace graspscope::app
