// Routes of the index and of one run: the runs found, a run's manifest and files, and a
// session's view, depth image and aligned crops.
#include <fstream>
#include <sstream>

#include "api_error.hpp"
#include "api_request.hpp"
#include "graspscope/core/atomic_file.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/export/viewer_data.hpp"
#include "graspscope/sessions/grasp_crop.hpp"
#include "served_file.hpp"
#include "viewer_api.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;
namespace {

constexpr std::size_t kSessionsKept = 16;  // about 1 MB each for the demo's

}  // namespace

void ViewerApi::add_routes(httplib::Server& server) {
  add_index_routes(server);
  add_session_routes(server);
  add_dataset_routes(server);
  add_confusion_routes(server);
  add_label_routes(server);
}

CatalogueEntry ViewerApi::entry(const httplib::Request& request, const std::string& kind) {
  return entry(std::string(request.matches[1]), kind);
}

CatalogueEntry ViewerApi::entry(const std::string& id, const std::string& kind) {
  const std::optional<CatalogueEntry> e = catalogue_.find(id);
  if (!e) throw ApiError(404, "run '" + id + "': not in the index (reload it?)");
  if (!kind.empty() && e->kind != kind)
    throw ApiError(404, "run '" + id + "' is a " + e->kind + ", not a " + kind);
  return *e;
}

void ViewerApi::add_index_routes(httplib::Server& server) {
  add_api_route(server, "/api/runs", [this](const httplib::Request&, httplib::Response& res) {
    nlohmann::json runs = nlohmann::json::array();
    for (const CatalogueEntry& e : catalogue_.scan())
      runs.push_back({{"id", e.id},
                      {"kind", e.kind},
                      {"name", e.name},
                      {"modified", e.modified},
                      {"summary", e.summary}});
    answer_json(res, {{"runs", runs}});
  });
  add_api_route(server, R"(/api/runs/([0-9a-f]{16}))",
                [this](const httplib::Request& req, httplib::Response& res) {
                  const CatalogueEntry e = entry(req, "");
                  nlohmann::json artifacts = nlohmann::json::array();
                  for (const Artifact& a : e.artifacts)
                    artifacts.push_back({{"path", a.path}, {"kind", a.kind}});
                  answer_json(res, {{"id", e.id},
                                    {"kind", e.kind},
                                    {"name", e.name},
                                    {"modified", e.modified},
                                    {"summary", e.summary},
                                    {"artifacts", artifacts}});
                });
  add_api_route(server, R"(/api/runs/([0-9a-f]{16})/files/(.+))",
                [this](const httplib::Request& req, httplib::Response& res) {
                  const CatalogueEntry e = entry(req, "");
                  const fs::path path = served_file(e, req.matches[2], catalogue_);
                  res.set_content(read_file(path), content_type(path));
                });
}

std::shared_ptr<const ViewerApi::LoadedSession> ViewerApi::session(const CatalogueEntry& e) {
  const fs::path results = e.folder / "results.json";
  std::error_code ec;
  const auto modified = fs::last_write_time(results, ec);
  if (ec) throw ApiError(404, "session " + e.name + ": results.json is gone");
  {
    std::lock_guard lock(mutex_);
    if (const auto found = sessions_.find(e.folder);
        found != sessions_.end() && found->second->modified == modified)
      return found->second;
  }
  auto loaded = std::make_shared<LoadedSession>();
  loaded->modified = modified;
  auto saved = std::make_shared<exporting::SavedSession>(exporting::read_saved_session(results));
  const std::string files_url = "api/runs/" + e.id + "/files/";
  exporting::SessionViewFiles files;
  files.depth = "api/runs/" + e.id + "/depth.png";
  if (e.has_artifact("color.png")) files.color = files_url + "color.png";
  files.figures = served_figures(e);
  if (e.has_artifact("session.yaml"))
    files.session_yaml = read_file(served_file(e, "session.yaml", catalogue_));
  nlohmann::json view = exporting::session_view_json(*saved, files);
  view["id"] = e.id;
  view["name"] = e.name;
  loaded->view = json_text(view);
  loaded->depth_png = exporting::depth_view_png(saved->depth);
  loaded->session = std::move(saved);
  std::lock_guard lock(mutex_);
  if (sessions_.size() >= kSessionsKept) sessions_.clear();  // memory bounded: read again later
  sessions_[e.folder] = loaded;
  return loaded;
}

void ViewerApi::add_session_routes(httplib::Server& server) {
  add_api_route(server, R"(/api/runs/([0-9a-f]{16})/session)",
                [this](const httplib::Request& req, httplib::Response& res) {
                  res.set_content(session(entry(req, "session"))->view, kJsonType);
                });
  add_api_route(server, R"(/api/runs/([0-9a-f]{16})/depth.png)",
                [this](const httplib::Request& req, httplib::Response& res) {
                  res.set_content(session(entry(req, "session"))->depth_png, "image/png");
                });
  // The aligned crop of one candidate: ?run=R (0 the session's scorer, 1 the compared one)
  // &iteration=I&grasp=ID.
  add_api_route(server, R"(/api/runs/([0-9a-f]{16})/crop.png)",
                [this](const httplib::Request& req, httplib::Response& res) {
                  const auto loaded = session(entry(req, "session"));
                  const exporting::SavedSession& s = *loaded->session;
                  const long long run = integer_param(req, "run", 0, 0, s.comparison ? 1 : 0);
                  const sessions::CemResult& cem = run == 0 ? s.cem : s.comparison->second;
                  const long long iteration = integer_param(
                      req, "iteration", 0, 0, static_cast<long long>(cem.iterations.size()) - 1);
                  const long long id = integer_param(req, "grasp", 0, 0, (1ll << 53));
                  for (const sessions::CemCandidate& c : cem.iterations[iteration].candidates)
                    if (c.id == static_cast<std::uint64_t>(id)) {
                      const sessions::GraspCrop crop = sessions::crop_grasp(s.depth, c.grasp);
                      res.set_content(exporting::depth_view_png(crop.depth), "image/png");
                      return;
                    }
                  throw ApiError(404, "grasp " + std::to_string(id) + ": not in iteration " +
                                          std::to_string(iteration));
                });
}

}  // namespace graspscope::serve
