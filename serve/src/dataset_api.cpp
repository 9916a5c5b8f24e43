// Routes of a Dex-Net dataset and of an audit: the metric's histogram binned by any method with
// the same code as `bins`, the datapoints of a class or a filter (the ones nearest an edge first
// on request), each datapoint's image, and an audit's saved results with its dataset.
#include <algorithm>
#include <cmath>
#include <numeric>

#include "api_error.hpp"
#include "api_request.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/core/random_stream.hpp"
#include "graspscope/export/binning_json.hpp"
#include "graspscope/export/viewer_data.hpp"
#include "graspscope/sessions/datapoint_filter.hpp"
#include "served_file.hpp"
#include "viewer_api.hpp"

namespace graspscope::serve {
namespace fs = std::filesystem;
namespace {

constexpr int kHistogramBins = 60;
constexpr std::size_t kDatasetsKept = 4;

sessions::BinOptions bin_options(const httplib::Request& req) {
  sessions::BinOptions o;
  try {
    o.method = sessions::parse_bin_method(text_param(req, "method", "jenks-normalised", 40),
                                          "parameter 'method'");
  } catch (const Error& e) {
    throw ApiError(400, e.what());
  }
  o.classes = static_cast<int>(integer_param(req, "classes", o.classes, 2, 64));
  o.threshold = number_param(req, "threshold", o.threshold, -1e30, 1e30);
  return o;
}

// Counts of the finite values over kHistogramBins equal bins between their extremes.
nlohmann::json histogram_json(const std::vector<float>& values) {
  float lo = INFINITY, hi = -INFINITY;
  for (const float v : values)
    if (std::isfinite(v)) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  std::vector<std::size_t> counts(kHistogramBins, 0);
  if (!std::isfinite(lo)) return {{"lo", 0}, {"hi", 0}, {"counts", counts}};
  const double width = hi > lo ? (double(hi) - lo) / kHistogramBins : 1.0;
  for (const float v : values)
    if (std::isfinite(v))
      ++counts[std::min<std::size_t>(kHistogramBins - 1,
                                     static_cast<std::size_t>((v - lo) / width))];
  return {{"lo", lo}, {"hi", hi}, {"counts", counts}};
}

// The distance of v to the nearest edge, relative to the edges' span (infinite with no edges).
double edge_distance(double v, const std::vector<double>& edges) {
  double d = INFINITY;
  for (const double e : edges) d = std::min(d, std::abs(v - e));
  const double span = edges.size() > 1 ? edges.back() - edges.front() : 1.0;
  return d / (span > 0 ? span : 1.0);
}

// What /bins and /datapoints share: the dataset, its metric and the binning asked for.
struct BinnedRequest {
  std::shared_ptr<DatasetView> view;
  std::string metric;
  sessions::BinOptions options;
  std::shared_ptr<const DatasetView::Binned> binned;
};

}  // namespace

std::shared_ptr<DatasetView> ViewerApi::dataset(const CatalogueEntry& e) {
  std::lock_guard lock(mutex_);
  // Each view keeps its scalar columns; a few datasets at once, the others read again.
  if (!datasets_.count(e.folder) && datasets_.size() >= kDatasetsKept) datasets_.clear();
  auto& view = datasets_[e.folder];
  if (!view) view = std::make_shared<DatasetView>(e.folder);
  return view;
}

void ViewerApi::add_dataset_routes(httplib::Server& server) {
  const auto binned_request = [this](const httplib::Request& req) {
    BinnedRequest r;
    r.view = dataset(entry(req, "dataset"));
    r.metric = text_param(req, "metric", "robust_ferrari_canny", 200);
    r.options = bin_options(req);
    r.binned = r.view->binned(r.metric, r.options);
    return r;
  };
  add_api_route(server, R"(/api/runs/([0-9a-f]{16})/dataset)",
                [this](const httplib::Request& req, httplib::Response& res) {
                  const CatalogueEntry e = entry(req, "dataset");
                  const auto view = dataset(e);
                  answer_json(res, {{"id", e.id},
                                    {"name", e.name},
                                    {"fields", view->fields()},
                                    {"shards", view->shards()},
                                    {"methods", [] {
                                       nlohmann::json names = nlohmann::json::array();
                                       for (auto m : sessions::all_bin_methods())
                                         names.push_back(sessions::bin_method_name(m));
                                       return names;
                                     }()}});
                });
  // ?metric=F&method=M&classes=K&threshold=T: counts, edges, GVF and edge stability.
  add_api_route(
      server, R"(/api/runs/([0-9a-f]{16})/bins)",
      [binned_request](const httplib::Request& req, httplib::Response& res) {
        const auto [view, metric, options, binned] = binned_request(req);
        const std::vector<float>& values = view->column(metric);
        const std::vector<std::uint8_t> collided = view->collisions();
        std::vector<float> binned_values;  // the values of classes >= 1, as the histogram shows
        for (std::size_t i = 0; i < values.size(); ++i)
          if (collided.empty() ? values[i] != 0.0f : !collided[i])
            binned_values.push_back(values[i]);
        answer_json(res, {{"metric", metric},
                          {"datapoints", values.size()},
                          {"damaged_shards", view->damaged_shards()},
                          {"histogram", histogram_json(binned_values)},
                          {"binning", exporting::binning_json(binned->binning)},
                          {"stability", exporting::edge_stability_json(binned->stability)}});
      });
  // The datapoints of ?class=K (all classes: -1) of a binning (as /bins), passing ?filter=EXPR,
  // in index order, ?order=edge (nearest an edge first) or ?order=random&seed=S (a shuffle that
  // the seed fixes), a page at a time.
  add_api_route(
      server, R"(/api/runs/([0-9a-f]{16})/datapoints)",
      [binned_request](const httplib::Request& req, httplib::Response& res) {
        const auto [view, metric, options, binned] = binned_request(req);
        const long long wanted_class = integer_param(req, "class", -1, -1, 63);
        const std::string order = text_param(req, "order", "index", 10);
        if (order != "index" && order != "edge" && order != "random")
          throw ApiError(
              400, "parameter 'order': expected index, edge or random, found '" + order + "'");
        const auto seed = static_cast<std::uint64_t>(integer_param(req, "seed", 0, 0, 1ll << 62));
        const std::vector<float>& values = view->column(metric);
        std::vector<std::uint8_t> passes(values.size(), 1);
        const std::string expression = text_param(req, "filter", "", 1000);
        if (!expression.empty()) {
          std::optional<sessions::DatapointFilter> filter;
          try {
            filter.emplace(expression);
          } catch (const Error& error) {
            throw ApiError(400, error.what());
          }
          std::map<std::string, std::span<const float>> columns;
          for (const std::string& f : filter->fields()) columns[f] = view->column(f);
          passes = filter->evaluate(columns);
        }
        std::vector<std::size_t> chosen;
        for (std::size_t i = 0; i < values.size(); ++i)
          if (passes[i] && (wanted_class < 0 || binned->labels[i] == wanted_class))
            chosen.push_back(i);
        const std::vector<double>& edges = binned->binning.edges;
        if (order == "edge")
          std::stable_sort(chosen.begin(), chosen.end(), [&](std::size_t a, std::size_t b) {
            return edge_distance(values[a], edges) < edge_distance(values[b], edges);
          });
        if (order == "random") {  // Fisher-Yates on the seed's stream: the same sample each time
          RandomStream random(seed);
          for (std::size_t i = chosen.size(); i > 1; --i)
            std::swap(chosen[i - 1], chosen[random.engine()() % i]);
        }
        nlohmann::json items = nlohmann::json::array();
        const PageRange range = page_range(req, chosen.size(), 100);
        for (std::size_t k = range.first; k < range.last; ++k) {
          const std::size_t i = chosen[k];
          const auto [shard, row] = view->locate(i);
          items.push_back({{"index", i},
                           {"shard", shard},
                           {"row", row},
                           {"metric", std::isfinite(values[i]) ? nlohmann::json(values[i])
                                                               : nlohmann::json(nullptr)},
                           {"class", binned->labels[i]},
                           {"edge_distance", edge_distance(values[i], edges)}});
        }
        answer_json(res, {{"total", chosen.size()},
                          {"page", range.page},
                          {"per_page", range.per_page},
                          {"items", std::move(items)}});
      });
  // ?index=N[&field=depth_ims_tf_table]: the datapoint's image as a PNG, gray_r over its range.
  add_api_route(server, R"(/api/runs/([0-9a-f]{16})/datapoint.png)",
                [this](const httplib::Request& req, httplib::Response& res) {
                  const auto view = dataset(entry(req, "dataset"));
                  const auto index = integer_param(req, "index", 0, 0, 1ll << 40);
                  const std::string field = text_param(req, "field", "depth_ims_tf_table", 200);
                  res.set_content(exporting::depth_view_png(view->image(index, field)),
                                  "image/png");
                });
  add_api_route(server, R"(/api/runs/([0-9a-f]{16})/audit)",
                [this](const httplib::Request& req, httplib::Response& res) {
                  const CatalogueEntry e = entry(req, "audit");
                  const nlohmann::json audit = read_json_file(e.folder / "audit.json");
                  nlohmann::json dataset_id = nullptr;
                  if (const auto d = catalogue_.dataset_at(audit.value("dataset", "")))
                    dataset_id = d->id;
                  answer_json(res, {{"id", e.id},
                                    {"name", e.name},
                                    {"audit", audit},
                                    {"dataset_id", dataset_id},
                                    {"figures", exporting::figures_json(served_figures(e))}});
                });
}

}  // namespace graspscope::serve
