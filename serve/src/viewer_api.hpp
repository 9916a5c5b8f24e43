// The viewer's API: GET routes under /api/ answering JSON (and PNG images) about the runs the
// catalogue indexes. Each route's handler throws ApiError for what it cannot answer;
// add_api_route turns that (and graspscope::Error, and anything else) into a JSON error.
#pragma once

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <string>

#include "dataset_view.hpp"
#include "graspscope/export/saved_session.hpp"
#include "graspscope/serve/label_store.hpp"
#include "http_library.hpp"
#include "run_catalogue.hpp"

namespace graspscope::serve {

using ApiHandler = std::function<void(const httplib::Request&, httplib::Response&)>;

// Registers a GET route whose handler's errors are answered {"error": "..."} with their status:
// an ApiError's, 400 for bad input (graspscope::Error), 500 for anything else.
void add_api_route(httplib::Server& server, const std::string& pattern, ApiHandler handler);
// The same for a POST route whose body is JSON: 415 for another Content-Type, 400 for a body that
// is not a JSON object, 403 for a request from a page of another origin.
using ApiPostHandler =
    std::function<void(const nlohmann::json& body, const httplib::Request&, httplib::Response&)>;
void add_api_post_route(httplib::Server& server, const std::string& pattern,
                        ApiPostHandler handler);
// JSON answers go out as "application/json; charset=utf-8", a type cpp-httplib does not compress:
// it would brotli-compress "application/json" at its slowest setting, 250 ms for a session's view.
constexpr char kJsonType[] = "application/json; charset=utf-8";
// The text of an answer's JSON: bytes that are not UTF-8 (a request's path or parameter, a folder
// name, a session file) quoted as U+FFFD.
std::string json_text(const nlohmann::json& body);
void answer_json(httplib::Response& response, const nlohmann::json& body);
void answer_error(httplib::Response& response, int status, const std::string& message);

// Where labels go: the store (none when it could not be opened: then `problem` says why) and
// the user a label is by when the page names none.
struct LabelSink {
  std::unique_ptr<LabelStore> store;
  std::string problem;
  std::string user;
};

class ViewerApi {
 public:
  ViewerApi(RunCatalogue& catalogue, LabelSink& labels) : catalogue_(catalogue), labels_(labels) {}
  void add_routes(httplib::Server& server);

 private:
  void add_index_routes(httplib::Server& server);
  void add_session_routes(httplib::Server& server);
  void add_dataset_routes(httplib::Server& server);
  void add_confusion_routes(httplib::Server& server);
  void add_label_routes(httplib::Server& server);
  // The target a label request names: {"run": ID, "index": N} for a datapoint, {"run": ID,
  // "part": R, "grasp": G} for a grasp; ApiError 400/404 when it names nothing that exists.
  LabelTarget label_target(const nlohmann::json& body);
  LabelStore& store();  // ApiError 503 when there is none

  // The entry of the id in the route, ApiError 404 when there is none or it is of another kind.
  CatalogueEntry entry(const httplib::Request& request, const std::string& kind);
  CatalogueEntry entry(const std::string& id, const std::string& kind);
  // A session folder read back, kept until its results.json changes.
  struct LoadedSession {
    std::filesystem::file_time_type modified;
    std::shared_ptr<const exporting::SavedSession> session;
    std::string view;       // the session view's JSON text
    std::string depth_png;  // its depth image
  };
  std::shared_ptr<const LoadedSession> session(const CatalogueEntry& entry);
  std::shared_ptr<DatasetView> dataset(const CatalogueEntry& entry);

  RunCatalogue& catalogue_;
  LabelSink& labels_;
  std::mutex mutex_;
  std::map<std::filesystem::path, std::shared_ptr<const LoadedSession>> sessions_;
  std::map<std::filesystem::path, std::shared_ptr<DatasetView>> datasets_;
};

}  // namespace graspscope::serve
