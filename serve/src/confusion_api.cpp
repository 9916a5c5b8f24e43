// Routes of a confusion folder: its metrics, and the samples of any cell of any model's matrix
// with their truth, prediction, class probabilities and datapoint (whose image the dataset's
// routes answer when the dataset is indexed).
#include "api_error.hpp"
#include "api_request.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/export/confusion_samples_file.hpp"
#include "graspscope/export/viewer_data.hpp"
#include "served_file.hpp"
#include "viewer_api.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;
namespace {

bool has_samples(const CatalogueEntry& e) { return e.has_artifact("samples.npz"); }

}  // namespace

void ViewerApi::add_confusion_routes(httplib::Server& server) {
  add_api_route(
      server, R"(/api/runs/([0-9a-f]{16})/confusion)",
      [this](const httplib::Request& req, httplib::Response& res) {
        const CatalogueEntry e = entry(req, "confusion");
        const nlohmann::json metrics = read_json_file(e.folder / "metrics.json");
        nlohmann::json models =
            metrics.contains("models") ? metrics.at("models") : nlohmann::json::array({metrics});
        nlohmann::json dataset_id = nullptr;
        if (has_samples(e)) {
          const exporting::ConfusionSamples s =
              exporting::read_confusion_samples(served_file(e, "samples.npz", catalogue_));
          if (s.dataset)
            if (const auto d = catalogue_.dataset_at(*s.dataset)) dataset_id = d->id;
        }
        answer_json(res, {{"id", e.id},
                          {"name", e.name},
                          {"models", models},
                          {"has_samples", has_samples(e)},
                          {"dataset_id", dataset_id},
                          {"figures", exporting::figures_json(served_figures(e))}});
      });
  // ?model=M&truth=T&pred=P&page=N&per_page=K: the samples of one cell.
  add_api_route(
      server, R"(/api/runs/([0-9a-f]{16})/cell)",
      [this](const httplib::Request& req, httplib::Response& res) {
        const CatalogueEntry e = entry(req, "confusion");
        if (!has_samples(e))
          throw ApiError(404, "confusion " + e.name +
                                  " has no samples.npz (made before the viewer: run it again)");
        const exporting::ConfusionSamples s =
            exporting::read_confusion_samples(served_file(e, "samples.npz", catalogue_));
        const auto model = static_cast<std::size_t>(
            integer_param(req, "model", 0, 0, static_cast<long long>(s.predicted.size()) - 1));
        const long long truth = integer_param(req, "truth", 0, 0, s.classes - 1);
        const long long pred = integer_param(req, "pred", 0, 0, s.classes - 1);
        const PageRange range = page_range(req, s.truth.size(), 48);
        nlohmann::json answer = exporting::confusion_cell_json(
            s, model, static_cast<int>(truth), static_cast<int>(pred), range.first,
            static_cast<std::size_t>(range.per_page));
        answer["page"] = range.page;
        // The folder's montage of the cell (of the first model's matrix), when it drew one.
        const std::string montage =
            "cells/true_" + std::to_string(truth) + "_pred_" + std::to_string(pred) + ".png";
        if (model == 0 && std::filesystem::exists(e.folder / montage))
          answer["montage"] = "api/runs/" + e.id + "/files/" + montage;
        answer_json(res, answer);
      });
}

}  // namespace graspscope::serve
