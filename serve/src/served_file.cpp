#include "served_file.hpp"

#include <algorithm>
#include <map>

#include "api_error.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;

fs::path served_file(const CatalogueEntry& entry, const std::string& relative,
                     const RunCatalogue& catalogue) {
  const fs::path asked(relative);
  if (relative.empty() || asked.is_absolute() ||
      std::any_of(asked.begin(), asked.end(),
                  [](const fs::path& part) { return part == ".." || part == "."; }))
    throw ApiError(403, "file '" + relative + "': not a path inside the run's folder");
  const bool listed =
      std::any_of(entry.artifacts.begin(), entry.artifacts.end(), [&](const Artifact& a) {
        const std::string& artifact = a.path;
        return artifact == relative || (artifact.ends_with('/') && relative.starts_with(artifact) &&
                                        relative.size() > artifact.size());
      });
  if (!listed) throw ApiError(404, "file '" + relative + "': not listed in the run's manifest");
  std::error_code ec;
  const fs::path path = fs::canonical(entry.folder / asked, ec);
  if (ec) throw ApiError(404, "file '" + relative + "': not found");
  const auto [f, p] =
      std::mismatch(entry.folder.begin(), entry.folder.end(), path.begin(), path.end());
  if (f != entry.folder.end() || !catalogue.inside_roots(path))
    throw ApiError(403, "file '" + relative + "': a link out of the run's folder");
  if (!fs::is_regular_file(path, ec))
    throw ApiError(404, "file '" + relative + "': not a regular file");
  return path;
}

std::vector<exporting::ViewFigure> served_figures(const CatalogueEntry& entry) {
  std::vector<exporting::ViewFigure> figures;
  for (const Artifact& a : entry.artifacts)
    if (a.path.ends_with(".png") && a.path.find('/') == std::string::npos &&
        a.path != "color.png" && a.path != "depth.png" && a.path != "mask.png")
      figures.push_back({a.path, a.kind, "api/runs/" + entry.id + "/files/" + a.path});
  return figures;
}

std::string content_type(const fs::path& path) {
  static const std::map<std::string, std::string> types = {
      {".png", "image/png"},
      {".svg", "image/svg+xml"},
      {".pdf", "application/pdf"},
      {".json", "application/json; charset=utf-8"},
      {".html", "text/html; charset=utf-8"},
      {".yaml", "text/plain; charset=utf-8"},
      {".csv", "text/csv; charset=utf-8"},
      {".txt", "text/plain; charset=utf-8"},
      {".intr", "application/json; charset=utf-8"},
      {".tf", "text/plain; charset=utf-8"}};
  const auto found = types.find(path.extension().string());
  return found == types.end() ? "application/octet-stream" : found->second;
}

}  // namespace graspscope::serve
