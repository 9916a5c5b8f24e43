#include "graspscope/export/dataset_figures.hpp"

#include <algorithm>
#include <cstdio>
#include <map>
#include <sstream>

#include "fit_to_style.hpp"
#include "graspscope/core/error.hpp"
#include "graspscope/core/json_file.hpp"
#include "graspscope/overlays/confusion_figure.hpp"
#include "graspscope/overlays/crop_montage.hpp"
#include "graspscope/overlays/figure_size.hpp"
#include "graspscope/overlays/label_figures.hpp"
#include "graspscope/sessions/datapoint_image.hpp"
#include "graspscope/sessions/quality_bins.hpp"
#include "graspscope/sessions/tensor_dataset_reader.hpp"

namespace graspscope::exporting {
namespace fs = std::filesystem;
namespace {

constexpr DatasetFigure kAll[] = {DatasetFigure::kHistogram, DatasetFigure::kEdges,
                                  DatasetFigure::kCounts,    DatasetFigure::kSamples,
                                  DatasetFigure::kConfusion, DatasetFigure::kDifferences};

// j[key], an Error naming source (and what the figure needs it for) when it is missing.
const nlohmann::json& member(const nlohmann::json& j, const char* key, const fs::path& source) {
  if (!j.is_object() || !j.contains(key))
    throw_file_error(source, std::string("has no \"") + key +
                                 "\" to draw the figure from (written by another graspscope? "
                                 "run it again)");
  return j[key];
}

std::vector<double> numbers(const nlohmann::json& j, const char* key, const fs::path& source) {
  const nlohmann::json& list = member(j, key, source);
  std::vector<double> values;
  if (!list.is_array()) throw_file_error(source, std::string("\"") + key + "\" is not a list");
  for (const auto& v : list) {
    if (!v.is_number())
      throw_file_error(source, std::string("\"") + key + "\" holds a value that is no number");
    values.push_back(v.get<double>());
  }
  return values;
}

std::optional<double> number_or_null(const nlohmann::json& j, const char* key,
                                     const fs::path& source) {
  const nlohmann::json& v = member(j, key, source);
  if (v.is_null()) return std::nullopt;
  if (!v.is_number()) throw_file_error(source, std::string("\"") + key + "\" is not a number");
  return v.get<double>();
}

// The binning methods of audit.json other than the threshold, in the order the audit lists them
// (all_bin_methods: percentile, log, jenks, jenks-normalised), with their JSON.
std::vector<std::pair<std::string, const nlohmann::json*>> class_methods(const nlohmann::json& a,
                                                                         const fs::path& source) {
  const nlohmann::json& methods = member(a, "methods", source);
  std::vector<std::pair<std::string, const nlohmann::json*>> list;
  for (const sessions::BinMethod m : sessions::all_bin_methods()) {
    const std::string name = sessions::bin_method_name(m);
    if (m != sessions::BinMethod::kThreshold && methods.contains(name))
      list.emplace_back(name, &methods[name]);
  }
  if (list.empty()) throw_file_error(source, "has no binning methods to draw");
  return list;
}

overlays::MetricHistogram metric_histogram(const nlohmann::json& a, const fs::path& source,
                                           const FigureStyle& style, bool edges) {
  overlays::MetricHistogram h;
  const nlohmann::json& histogram = member(a, "histogram", source);
  h.metric = member(a, "metric", source).get<std::string>();
  h.bins.edges = numbers(histogram, "edges", source);
  h.bins.counts = numbers(histogram, "counts", source);
  h.collisions = member(a, "collisions", source).get<std::uint64_t>();
  h.threshold = member(a, "threshold", source).get<double>();
  if (edges)
    for (const auto& [name, method] : class_methods(a, source))
      h.edge_sets.push_back({name, numbers(*method, "edges", source)});
  h.dpi = style.dpi;
  h.size = style.size;
  h.font_pt = style.font_pt;
  return h;
}

overlays::ClassCounts class_counts(const nlohmann::json& a, const fs::path& source,
                                   const FigureStyle& style) {
  overlays::ClassCounts c;
  for (const auto& [name, method] : class_methods(a, source)) {
    std::vector<std::uint64_t> counts;
    for (double v : numbers(*method, "counts", source))
      counts.push_back(static_cast<std::uint64_t>(v));
    c.methods.push_back({name, std::move(counts)});
  }
  c.classes = overlays::class_value_labels(static_cast<int>(c.methods.front().counts.size()));
  c.log_y = true;  // collisions dwarf the other classes
  c.dpi = style.dpi;
  c.size = style.size;
  c.font_pt = style.font_pt;
  return c;
}

struct Montage {
  std::vector<cv::Mat> crops;
  std::vector<std::string> captions;
};

// The first `columns` samples of each class, a row a class: its class and value under the first,
// each other's datapoint row under it.
Montage class_montage(const nlohmann::json& classes, const fs::path& source,
                      const ClassSampleImages& images, int columns) {
  Montage m;
  for (std::size_t c = 0; c < classes.size(); ++c) {
    const nlohmann::json& one = classes[c];
    const nlohmann::json& list = member(one, "samples", source);
    char caption[64];
    std::snprintf(caption, sizeof caption, "class %d\n(%.1f)",
                  member(one, "label", source).get<int>(),
                  member(one, "value", source).get<double>());
    for (int k = 0; k < columns; ++k) {
      const bool have = k < static_cast<int>(list.size());
      m.crops.push_back(have ? images.at(c).at(k) : cv::Mat());
      std::string text;
      if (have && k == 0) text = caption;
      if (have && k > 0) text.append("#").append(std::to_string(list[k]["row"].get<std::size_t>()));
      m.captions.push_back(text);
    }
  }
  return m;
}

// Whether every caption's lines are no wider than their cells at font_pt (the montage would set
// them smaller).
bool captions_fit(const Montage& m, const overlays::CropMontageOptions& o, const std::string& title,
                  double font_pt) {
  const auto l = overlays::crop_montage_layout(m.crops, m.captions, title, o);
  for (std::size_t i = 0; i < m.captions.size() && i < l.cells.size(); ++i) {
    std::istringstream lines(m.captions[i]);
    for (std::string line; std::getline(lines, line);)
      if (overlays::measure_text(line, {.size_pt = font_pt}).width > l.cells[i].width) return false;
  }
  return true;
}

// At a size, as many samples of each class a row as the width holds with their captions at the
// font size.
void write_class_samples(const nlohmann::json& a, const fs::path& source,
                         const ClassSampleImages& images, const FigureStyle& style,
                         const fs::path& out) {
  const nlohmann::json& samples = member(a, "class_samples", source);
  const nlohmann::json& classes = member(samples, "classes", source);
  const std::string title =
      "random samples per class (" + member(samples, "method", source).get<std::string>() + ")";
  overlays::CropMontageOptions montage;
  montage.columns = std::max(member(samples, "per_class", source).get<int>(), 1);
  montage.dpi = style.dpi;
  Montage m = class_montage(classes, source, images, montage.columns);
  const double own_cell_in = montage.cell_in;  // each column count's search starts from it
  for (; !style.size.empty(); --montage.columns) {
    m = class_montage(classes, source, images, montage.columns);
    montage.cell_in = own_cell_in;
    try {
      fit_to_style(
          montage.cell_in,
          [&] { return overlays::crop_montage_layout(m.crops, m.captions, title, montage); },
          style);
      if (montage.columns == 1 || captions_fit(m, montage, title, style.font_pt)) break;
    } catch (const Error&) {
      if (montage.columns == 1) throw;
    }
  }
  overlays::write_crop_montage(m.crops, m.captions, title, montage, out);
}

// The models of metrics.json: one model's metrics, or {"models": [...]}.
std::vector<const nlohmann::json*> models_of(const nlohmann::json& m, const fs::path& source) {
  std::vector<const nlohmann::json*> models;
  if (m.is_object() && m.contains("models") && m["models"].is_array()) {
    for (const auto& one : m["models"]) models.push_back(&one);
  } else if (m.is_object() && m.contains("matrix")) {
    models.push_back(&m);
  }
  if (models.empty())
    throw_file_error(source, "holds no confusion matrix (expected the metrics.json of confusion)");
  return models;
}

std::string name_of(const nlohmann::json& model) {
  return model.contains("name") && model["name"].is_string() ? model["name"].get<std::string>()
                                                             : std::string();
}

void write_confusion(const nlohmann::json& m, const fs::path& source, const FigureStyle& style,
                     const fs::path& out) {
  std::vector<overlays::ConfusionPanel> panels;
  for (const nlohmann::json* model : models_of(m, source)) {
    overlays::ConfusionPanel p;
    p.name = name_of(*model);
    const nlohmann::json& matrix = member(*model, "matrix", source);
    if (!matrix.is_array()) throw_file_error(source, "\"matrix\" is not a list of rows");
    for (const auto& row : matrix) {
      std::vector<std::size_t> counts;
      if (!row.is_array()) throw_file_error(source, "\"matrix\" is not a list of rows");
      for (const auto& v : row) {
        if (!v.is_number_unsigned()) throw_file_error(source, "\"matrix\" holds a non-count");
        counts.push_back(v.get<std::size_t>());
      }
      p.counts.push_back(std::move(counts));
    }
    p.accuracy = number_or_null(*model, "accuracy", source);
    p.mae = number_or_null(*model, "mae", source);
    p.qwk = number_or_null(*model, "qwk", source);
    panels.push_back(std::move(p));
  }
  overlays::ConfusionFigureOptions o;
  const nlohmann::json& first = *models_of(m, source).front();
  if (first.contains("names") && first["names"].is_array())
    for (const auto& n : first["names"])
      if (n.is_string()) o.class_names.push_back(n.get<std::string>());
  o.colormap = style.colormap;
  o.dpi = style.dpi;
  o.size = style.size;
  o.font_pt = style.font_pt;
  overlays::write_confusion_figure(panels, o, out);
}

void write_differences(const nlohmann::json& m, const fs::path& source, const FigureStyle& style,
                       const fs::path& out) {
  std::vector<overlays::DifferenceSeries> series;
  for (const nlohmann::json* model : models_of(m, source))
    series.push_back({name_of(*model), numbers(*model, "difference_counts", source)});
  overlays::write_difference_figure(series, {style.dpi, style.size, style.font_pt}, out);
}

}  // namespace

const char* dataset_figure_name(DatasetFigure figure) {
  switch (figure) {
    case DatasetFigure::kHistogram:
      return "histogram";
    case DatasetFigure::kEdges:
      return "edges";
    case DatasetFigure::kCounts:
      return "counts";
    case DatasetFigure::kSamples:
      return "samples";
    case DatasetFigure::kConfusion:
      return "confusion";
    case DatasetFigure::kDifferences:
      break;
  }
  return "differences";
}

std::optional<DatasetFigure> find_dataset_figure(const std::string& name) {
  for (const DatasetFigure f : kAll)
    if (name == dataset_figure_name(f)) return f;
  return std::nullopt;
}

bool is_audit_figure(DatasetFigure figure) {
  return figure != DatasetFigure::kConfusion && figure != DatasetFigure::kDifferences;
}

ClassSampleImages read_class_sample_images(const nlohmann::json& a, const fs::path& source) {
  const nlohmann::json& samples = member(a, "class_samples", source);
  const fs::path dataset = member(a, "dataset", source).get<std::string>();
  const std::string field = member(samples, "image_field", source).get<std::string>();
  if (!fs::is_directory(dataset))
    throw_file_error(dataset, "is not there: the class samples are drawn from the dataset " +
                                  source.string() + " names");
  sessions::TensorDatasetReader reader(dataset);
  if (!reader.has_field(field)) throw_file_error(dataset, "has no field '" + field + "' to show");
  // (shard, index) -> where its image goes, so that each shard is read once.
  std::map<int, std::vector<std::tuple<std::size_t, std::size_t, std::size_t>>> wanted;
  const nlohmann::json& classes = member(samples, "classes", source);
  ClassSampleImages images(classes.size());
  for (std::size_t c = 0; c < classes.size(); ++c) {
    const nlohmann::json& list = member(classes[c], "samples", source);
    images[c].resize(list.size());
    for (std::size_t k = 0; k < list.size(); ++k)
      wanted[member(list[k], "shard", source).get<int>()].emplace_back(
          member(list[k], "index", source).get<std::size_t>(), c, k);
  }
  for (const auto& [number, places] : wanted) {
    const auto shard = std::find_if(
        reader.shards().begin(), reader.shards().end(),
        [number = number](const sessions::DatasetShard& d) { return d.number == number; });
    if (shard == reader.shards().end())
      throw_file_error(dataset,
                       "has no shard " + std::to_string(number) + ", which the audit read");
    const auto loaded = reader.load(*shard, {field});
    if (loaded.damaged_file) throw_file_error(*loaded.damaged_file, loaded.damage);
    const std::string file = reader.file(*shard, field).string();
    for (const auto& [index, c, k] : places)
      images[c][k] = sessions::datapoint_image(loaded.arrays.at(field), index, file);
  }
  return images;
}

void write_dataset_figure(DatasetFigure figure, const nlohmann::json& saved, const fs::path& source,
                          const FigureStyle& style, const fs::path& out,
                          const ClassSampleImages* images) {
  switch (figure) {
    case DatasetFigure::kHistogram:
    case DatasetFigure::kEdges:
      overlays::write_metric_histogram(
          metric_histogram(saved, source, style, figure == DatasetFigure::kEdges), out);
      return;
    case DatasetFigure::kCounts:
      overlays::write_class_counts(class_counts(saved, source, style), out);
      return;
    case DatasetFigure::kSamples:
      if (images != nullptr) {
        write_class_samples(saved, source, *images, style, out);
      } else {
        write_class_samples(saved, source, read_class_sample_images(saved, source), style, out);
      }
      return;
    case DatasetFigure::kConfusion:
      write_confusion(saved, source, style, out);
      return;
    case DatasetFigure::kDifferences:
      write_differences(saved, source, style, out);
      return;
  }
}

void redraw_dataset_figure(DatasetFigure figure, const fs::path& in, const FigureStyle& style,
                           const fs::path& out) {
  const bool audit = is_audit_figure(figure);
  const fs::path file = fs::is_directory(in) ? in / (audit ? "audit.json" : "metrics.json") : in;
  const nlohmann::json saved = read_json_file(file);
  if (audit && !has_schema(saved, "graspscope.audit/1"))
    throw_file_error(file, std::string("is not an audit.json (schema graspscope.audit/1): the ") +
                               dataset_figure_name(figure) + " figure is drawn from one");
  try {
    write_dataset_figure(figure, saved, file, style, out);
  } catch (const nlohmann::json::exception& e) {  // a value of another type than written
    throw_file_error(file, std::string("holds a value of the wrong type: ") + e.what());
  }
}

}  // namespace graspscope::exporting
