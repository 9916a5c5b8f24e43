#include "graspscope/sessions/scene_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <set>

#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"

namespace graspscope::sessions {
namespace fs = std::filesystem;

constexpr double kMinPoseProbability = 0.01;  // Dex-Net's cut

BuiltScene build_scene(const SceneSpec& spec) {
  BuiltScene built;
  built.scene.table.enabled = spec.table;
  built.scene.intrinsics = spec.camera.intrinsics;
  built.scene.camera_pose =
      spec.camera.pose ? *spec.camera.pose : render::top_down_camera(spec.camera.height);
  // autolab_core's convention: the pose goes from the intrinsics' frame to the world.
  built.scene.camera_pose.from_frame = spec.camera.intrinsics.frame;
  std::uint16_t next_id = 1;
  for (const ObjectSpec& object : spec.objects) {
    render::LoadedMesh loaded = render::load_mesh(object.mesh, object.load);
    PlacedObject placed;
    placed.name = object.name.empty() ? object.mesh.stem().string() : object.name;
    placed.mesh = object.mesh;
    placed.vertex_count = loaded.mesh.vertices.size();
    placed.triangle_count = loaded.mesh.triangles.size();
    placed.warnings = loaded.warnings;
    try {
      placed.mass = render::mass_properties(loaded.mesh, kObjectDensity);
      placed.stable_poses = render::stable_poses(loaded.mesh, placed.mass.center_of_mass, 0.0);
    } catch (const Error& e) {
      throw_file_error(object.mesh, e.what());  // a flat or degenerate mesh
    }
    for (const auto& w : placed.mass.warnings)
      placed.warnings.push_back(object.mesh.string() + ": " + w);
    const render::StablePose most_probable = placed.stable_poses.front();
    const double best = most_probable.probability;
    std::erase_if(placed.stable_poses,
                  [](const auto& p) { return p.probability < kMinPoseProbability; });
    if (placed.stable_poses.empty()) {
      // Round objects have no face that holds often; rest them on the likeliest one anyway.
      placed.stable_poses = {most_probable};
      placed.warnings.push_back(object.mesh.string() +
                                ": no stable pose has p >= 0.01 (a round "
                                "object?); using the most probable one, p = " +
                                std::to_string(best));
    }
    placed.stable_pose = object.stable_pose;
    const int count = static_cast<int>(placed.stable_poses.size());
    if (object.stable_pose < 0 || object.stable_pose >= count) {
      const std::string what = "stable pose " + std::to_string(object.stable_pose) +
                               " does not exist: " + object.mesh.string() + " has " +
                               std::to_string(count) + " stable poses with p >= 0.01 (indices 0.." +
                               std::to_string(count - 1) + ")";
      if (object.origin.empty()) throw_file_error(object.mesh, what);
      throw Error(object.origin + ".stable_pose: " + what);
    }
    Eigen::Isometry3d on_table = Eigen::Isometry3d::Identity();
    on_table.translation() << object.offset.x(), object.offset.y(), 0.0;
    on_table.rotate(Eigen::AngleAxisd(object.rotation, Eigen::Vector3d::UnitZ()));
    render::SceneObject scene_object;
    scene_object.name = placed.name;
    scene_object.mesh = std::make_shared<const render::TriangleMesh>(std::move(loaded.mesh));
    scene_object.pose = on_table * placed.stable_poses[object.stable_pose].pose;
    scene_object.id = next_id++;
    built.scene.objects.push_back(std::move(scene_object));
    built.objects.push_back(std::move(placed));
  }
  return built;
}

namespace {

class YamlReader {
 public:
  explicit YamlReader(fs::path file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& key,
                         const std::string& what) const {
    throw Error(where(node) + ": " + key + ": " + what);
  }

  // "scene.yaml:7", the file and the node's line.
  std::string where(const YAML::Node& node) const {
    std::string at = file_.string();
    if (node.Mark().line >= 0) at.append(1, ':').append(std::to_string(node.Mark().line + 1));
    return at;
  }

  // What a node holds, on one line, for "expected X, found Y".
  static std::string describe(const YAML::Node& node) {
    if (node.IsScalar()) return std::string(1, '\'').append(node.Scalar()).append(1, '\'');
    if (node.IsMap()) return "a mapping";
    if (node.IsSequence()) return "a list";
    return "nothing";
  }

  void only_keys(const YAML::Node& map, const std::string& key,
                 const std::set<std::string>& allowed) const {
    if (!map.IsMap()) fail(map, key, "expected a mapping");
    for (const auto& entry : map) {
      if (!entry.first.IsScalar()) fail(entry.first, key, "keys must be plain names");
      const std::string name = entry.first.Scalar();
      if (!allowed.contains(name)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(entry.first, key + "." + name, "unknown key (expected one of: " + list + ")");
      }
    }
  }

  double number(const YAML::Node& node, const std::string& key) const {
    try {
      const double value = node.as<double>();
      if (!std::isfinite(value)) fail(node, key, "must be a finite number");
      return value;
    } catch (const YAML::Exception&) {
      fail(node, key, "expected a number, found " + describe(node));
    }
  }

  template <typename T>
  T scalar(const YAML::Node& node, const std::string& key, const char* expected) const {
    try {
      return node.as<T>();
    } catch (const YAML::Exception&) {
      fail(node, key, std::string("expected ") + expected + ", found " + describe(node));
    }
  }

  const fs::path& file() const { return file_; }

 private:
  fs::path file_;
};

ObjectSpec read_object(const YamlReader& yaml, const YAML::Node& node, const std::string& key) {
  yaml.only_keys(node, key,
                 {"name", "mesh", "scale", "fit_size", "stable_pose", "rotation_deg", "offset"});
  ObjectSpec object;
  object.origin = yaml.where(node) + ": " + key;
  if (!node["mesh"]) yaml.fail(node, key + ".mesh", "missing (path to a mesh file)");
  const fs::path mesh = yaml.scalar<std::string>(node["mesh"], key + ".mesh", "a path");
  object.mesh = (yaml.file().parent_path() / mesh).lexically_normal();
  if (node["name"]) object.name = yaml.scalar<std::string>(node["name"], key + ".name", "a string");
  if (node["scale"]) object.load.scale = yaml.number(node["scale"], key + ".scale");
  if (node["fit_size"]) object.load.fit_size = yaml.number(node["fit_size"], key + ".fit_size");
  object.load.validate(object.origin);
  if (node["stable_pose"])
    object.stable_pose = yaml.scalar<int>(node["stable_pose"], key + ".stable_pose", "an integer");
  if (node["rotation_deg"])
    object.rotation =
        yaml.number(node["rotation_deg"], key + ".rotation_deg") * std::numbers::pi / 180;
  if (const YAML::Node offset = node["offset"]) {
    if (!offset.IsSequence() || offset.size() != 2)
      yaml.fail(offset, key + ".offset", "expected [x, y] in metres");
    object.offset = {yaml.number(offset[0], key + ".offset[0]"),
                     yaml.number(offset[1], key + ".offset[1]")};
  }
  return object;
}

}  // namespace

SceneSpec read_scene_file(const fs::path& path) {
  const std::string text = read_file(path);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw Error(path.string() + ":" + std::to_string(e.mark.line + 1) + ": invalid YAML: " + e.msg);
  }
  const YamlReader yaml(path);
  if (!root.IsMap() || !root["scene"])
    yaml.fail(root, "scene", "missing: the file needs a 'scene:' section");
  const YAML::Node scene = root["scene"];
  yaml.only_keys(scene, "scene", {"objects", "table", "camera_height"});
  SceneSpec spec;
  if (scene["table"])
    spec.table = yaml.scalar<bool>(scene["table"], "scene.table", "true or false");
  if (scene["camera_height"]) {
    spec.camera.height = yaml.number(scene["camera_height"], "scene.camera_height");
    if (spec.camera.height <= 0)
      yaml.fail(scene["camera_height"], "scene.camera_height", "must be positive metres");
  }
  const YAML::Node objects = scene["objects"];
  if (!objects || !objects.IsSequence() || objects.size() == 0)
    yaml.fail(scene, "scene.objects", "expected a list of at least one object");
  for (std::size_t i = 0; i < objects.size(); ++i) {
    spec.objects.push_back(
        read_object(yaml, objects[i], "scene.objects[" + std::to_string(i) + "]"));
  }
  return spec;
}

void write_scene_file(const SceneSpec& spec, const fs::path& path) {
  YAML::Emitter out;
  out.SetDoublePrecision(10);
  out << YAML::Comment(
      "The scene graspscope built (read back with `score --scene`); lengths in "
      "metres, angles in degrees.");
  out << YAML::BeginMap << YAML::Key << "scene" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "camera_height" << YAML::Value << spec.camera.height;
  out << YAML::Key << "table" << YAML::Value << spec.table;
  out << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const ObjectSpec& o : spec.objects) {
    out << YAML::BeginMap;
    if (!o.name.empty()) out << YAML::Key << "name" << YAML::Value << o.name;
    out << YAML::Key << "mesh" << YAML::Value << fs::absolute(o.mesh).lexically_normal().string();
    out << YAML::Key << "scale" << YAML::Value << o.load.scale;
    if (o.load.fit_size) out << YAML::Key << "fit_size" << YAML::Value << *o.load.fit_size;
    out << YAML::Key << "stable_pose" << YAML::Value << o.stable_pose;
    out << YAML::Key << "rotation_deg" << YAML::Value << o.rotation * 180 / std::numbers::pi;
    out << YAML::Key << "offset" << YAML::Value << YAML::Flow << YAML::BeginSeq << o.offset.x()
        << o.offset.y() << YAML::EndSeq;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap << YAML::EndMap;
  write_file_atomically(path, std::string(out.c_str()) + "\n");
}

}  // namespace graspscope::sessions
