// Which files the viewer may send: only an artifact its folder's manifest lists (or a file in a
// folder the manifest lists), inside the folder after every symbolic link is resolved, and a
// regular file. Anything else is answered 403 or 404 without touching the file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "graspscope/export/viewer_data.hpp"
#include "run_catalogue.hpp"

namespace graspscope::serve {

// ApiError 403 for a path that leaves the folder or the roots (.., absolute, a link out), 404 for
// one the manifest does not list or that is not a regular file.
std::filesystem::path served_file(const CatalogueEntry& entry, const std::string& relative,
                                  const RunCatalogue& catalogue);

// The figures of a run the page shows as they are: the PNGs its manifest lists in its own folder
// (not the frame's images: depth.png, color.png, mask.png), as served files.
std::vector<exporting::ViewFigure> served_figures(const CatalogueEntry& entry);

// The Content-Type of a file the viewer sends, by extension.
std::string content_type(const std::filesystem::path& path);

}  // namespace graspscope::serve
