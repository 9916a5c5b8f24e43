// Routes of labelling: a label or an undo of a datapoint or a grasp, answered once it is saved,
// and the current labels of a run's datapoints or grasps with who gave them.
#include <algorithm>
#include <iostream>
#include <map>
#include <set>

#include "api_error.hpp"
#include "graspscope/core/error.hpp"
#include "viewer_api.hpp"

namespace graspscope::serve {
namespace {

nlohmann::json label_json(const CurrentLabel& l) {
  return {{"user", l.user}, {"value", l.value}, {"note", l.note},
          {"tags", l.tags}, {"time", l.time},   {"event", l.event}};
}

std::int64_t integer_field(const nlohmann::json& body, const char* key, std::int64_t lo,
                           std::int64_t hi) {
  const auto found = body.find(key);
  if (found == body.end() || !found->is_number_integer())
    throw ApiError(400, std::string("body: '") + key + "' must be an integer");
  const auto v = found->get<std::int64_t>();
  if (v < lo || v > hi)
    throw ApiError(400, std::string("body: '") + key + "' must be in " + std::to_string(lo) +
                            " .. " + std::to_string(hi));
  return v;
}

std::string text_field(const nlohmann::json& body, const char* key, const std::string& fallback) {
  const auto found = body.find(key);
  if (found == body.end() || found->is_null()) return fallback;
  if (!found->is_string()) throw ApiError(400, std::string("body: '") + key + "' must be text");
  return found->get<std::string>();
}

}  // namespace

LabelStore& ViewerApi::store() {
  if (!labels_.store) throw ApiError(503, "labels cannot be saved: " + labels_.problem);
  return *labels_.store;
}

LabelTarget ViewerApi::label_target(const nlohmann::json& body) {
  const CatalogueEntry e = entry(text_field(body, "run", ""), "");
  LabelTarget t;
  t.source = e.folder.string();
  t.source_hash = e.identity;
  if (e.kind == "dataset") {
    t.kind = "datapoint";
    const auto [shard, row] =
        dataset(e)->locate(static_cast<std::size_t>(integer_field(body, "index", 0, 1ll << 40)));
    t.part = shard;
    t.item = static_cast<std::int64_t>(row);
  } else if (e.kind == "session") {
    t.kind = "grasp";
    const auto loaded = session(e);
    const exporting::SavedSession& s = *loaded->session;
    t.part = integer_field(body, "part", 0, s.comparison ? 1 : 0);
    t.item = integer_field(body, "grasp", 0, 1ll << 53);
    const sessions::CemResult& cem = t.part == 0 ? s.cem : s.comparison->second;
    const bool found =
        std::any_of(cem.iterations.begin(), cem.iterations.end(), [&](const auto& it) {
          return std::any_of(it.candidates.begin(), it.candidates.end(), [&](const auto& c) {
            return c.id == static_cast<std::uint64_t>(t.item);
          });
        });
    if (!found) throw ApiError(404, "grasp " + std::to_string(t.item) + ": not in this session");
  } else {
    throw ApiError(400, "run '" + e.id + "' is a " + e.kind +
                            ": only datapoints of datasets and "
                            "grasps of sessions are labelled");
  }
  return t;
}

void ViewerApi::add_label_routes(httplib::Server& server) {
  const auto labels_of = [this](const LabelTarget& t) {
    nlohmann::json list = nlohmann::json::array();
    for (const CurrentLabel& l : store().current_of(t)) list.push_back(label_json(l));
    return list;
  };
  // {"run", "index" | "part" + "grasp", "value", "note", "tags", "user"}: answered with the
  // saved event and the target's current labels, only after the label is committed.
  add_api_post_route(
      server, "/api/labels",
      [this, labels_of](const nlohmann::json& body, const httplib::Request&,
                        httplib::Response& res) {
        const LabelTarget t = label_target(body);
        const std::string user = text_field(body, "user", labels_.user);
        std::vector<std::string> tags;
        if (const auto found = body.find("tags"); found != body.end()) {
          if (!found->is_array() || !std::all_of(found->begin(), found->end(),
                                                 [](const auto& v) { return v.is_string(); }))
            throw ApiError(400, "body: 'tags' must be a list of text");
          tags = found->get<std::vector<std::string>>();
        }
        const std::int64_t event =
            store().add(t, user, text_field(body, "value", ""), text_field(body, "note", ""), tags);
        answer_json(res, {{"saved", true}, {"event", event}, {"labels", labels_of(t)}});
      });
  add_api_post_route(server, "/api/labels/undo",
                     [this, labels_of](const nlohmann::json& body, const httplib::Request&,
                                       httplib::Response& res) {
                       const LabelTarget t = label_target(body);
                       const auto event = store().undo(t, text_field(body, "user", labels_.user));
                       answer_json(res,
                                   {{"saved", event.has_value()},
                                    {"event", event ? nlohmann::json(*event) : nlohmann::json()},
                                    {"labels", labels_of(t)}});
                     });
  // Every current label of a run: {"user", "labels": [{"index" | "part" + "grasp", "labels":
  // [...], "disagree"}]}, for the page's marks and counts.
  add_api_route(server, R"(/api/runs/([0-9a-f]{16})/labels)",
                [this](const httplib::Request& req, httplib::Response& res) {
                  const CatalogueEntry e = entry(req, "");
                  if (e.kind != "dataset" && e.kind != "session")
                    throw ApiError(400, "a " + e.kind + " has no labels");
                  std::map<LabelTarget, std::vector<CurrentLabel>> by_target;
                  for (CurrentLabel& l : store().current(e.folder.string()))
                    if (l.target.source_hash == e.identity)
                      by_target[l.target].push_back(std::move(l));
                  std::shared_ptr<DatasetView> view;
                  if (e.kind == "dataset") view = dataset(e);
                  nlohmann::json items = nlohmann::json::array();
                  for (const auto& [t, labels] : by_target) {
                    nlohmann::json item;
                    if (view) {
                      const auto index = view->index_of(static_cast<int>(t.part),
                                                        static_cast<std::size_t>(t.item));
                      if (!index) continue;  // a shard now damaged or gone
                      item["index"] = *index;
                    } else {
                      item["part"] = t.part;
                      item["grasp"] = t.item;
                    }
                    std::set<std::string> values;
                    nlohmann::json list = nlohmann::json::array();
                    for (const CurrentLabel& l : labels) {
                      values.insert(l.value);
                      list.push_back(label_json(l));
                    }
                    item["labels"] = list;
                    item["disagree"] = values.size() > 1;
                    items.push_back(std::move(item));
                  }
                  answer_json(res, {{"user", labels_.user},
                                    {"store", labels_.store ? labels_.store->path().string() : ""},
                                    {"problem", labels_.problem},
                                    {"labels", std::move(items)}});
                });
}

}  // namespace graspscope::serve
