// scene.json, which `render` writes beside its frames (docs/formats.md): the objects with their
// mesh, mass properties and stable poses, the table and the camera; and, read back from an
// output folder, the stable poses a render into it again reuses. One writer beside its reader.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>

#include "graspscope/export/export.hpp"
#include "graspscope/sessions/scene_spec.hpp"

namespace graspscope::exporting {

GRASPSCOPE_EXPORT_API nlohmann::json scene_json(const sessions::BuiltScene& built);

// The stable poses of every object of a scene.json under its mesh's key ("mesh_hash"); objects
// resting as modelled have none. Error naming the file and the key where it is not such a file.
GRASPSCOPE_EXPORT_API sessions::KnownStablePoses read_known_stable_poses(
    const std::filesystem::path& file);

}  // namespace graspscope::exporting
