#include "graspscope/sessions/grasp_quality.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "graspscope/core/error.hpp"

namespace graspscope::sessions {

std::vector<double> class_values(int classes) {
  GS_CHECK(classes >= 2, "a quality model has at least two classes");
  std::vector<double> z(static_cast<std::size_t>(classes));
  for (int k = 0; k < classes; ++k) z[k] = static_cast<double>(k) / (classes - 1);
  return z;
}

std::vector<double> softmax(std::span<const double> logits) {
  GS_CHECK(!logits.empty(), "soft-max of no logits");
  const double top = *std::max_element(logits.begin(), logits.end());
  std::vector<double> p(logits.size());
  double sum = 0.0;
  for (std::size_t k = 0; k < logits.size(); ++k) sum += p[k] = std::exp(logits[k] - top);
  for (double& v : p) v /= sum;
  return p;
}

Quality quality_from_distribution(std::vector<double> p, const std::string& source) {
  if (p.size() < 2)
    throw Error(source + ": a quality distribution needs at least two classes, got " +
                std::to_string(p.size()));
  double sum = 0.0;
  for (double v : p) {
    if (!std::isfinite(v) || v < 0)
      throw Error(source + ": class probabilities must be finite and non-negative");
    sum += v;
  }
  if (sum <= 0) throw Error(source + ": class probabilities sum to zero");
  Quality q;
  const std::vector<double> z = class_values(static_cast<int>(p.size()));
  for (std::size_t k = 0; k < p.size(); ++k) {
    p[k] /= sum;
    q.expected += p[k] * z[k];
    if (p[k] > p[q.most_likely]) q.most_likely = static_cast<int>(k);
  }
  q.p = std::move(p);
  return q;
}

const char* model_outputs_name(ModelOutputs outputs) {
  return outputs == ModelOutputs::kLogits ? "logits" : "probabilities";
}

ModelOutputs parse_model_outputs(const std::string& text, const std::string& source) {
  if (text == "logits") return ModelOutputs::kLogits;
  if (text == "probabilities") return ModelOutputs::kProbabilities;
  throw Error(source + ": '" + text + "' is not one of logits, probabilities");
}

Quality quality_from_outputs(std::span<const double> values, ModelOutputs outputs,
                             const std::string& source) {
  for (double v : values)
    if (!std::isfinite(v)) throw Error(source + ": a model output is not a finite number");
  if (outputs == ModelOutputs::kLogits && values.size() >= 2)
    return quality_from_distribution(softmax(values), source);
  return quality_from_distribution({values.begin(), values.end()}, source);
}

int MetricBins::class_of(double metric, bool in_collision) const {
  if (in_collision || !(metric > 0)) return 0;
  return 1 + static_cast<int>(std::upper_bound(edges.begin(), edges.end(), metric) - edges.begin());
}

void MetricBins::validate(const std::string& source) const {
  if (edges.empty())
    throw Error(source + ": needs at least one bin edge (K - 2 edges for K classes)");
  for (std::size_t i = 0; i < edges.size(); ++i) {
    if (!std::isfinite(edges[i]) || edges[i] <= 0)
      throw Error(source + ": bin edges must be positive finite numbers");
    if (i > 0 && edges[i] <= edges[i - 1])
      throw Error(source + ": bin edges must be strictly ascending");
  }
}

MetricBins default_epsilon_bins() { return {{0.0005, 0.001, 0.0015, 0.002}}; }

}  // namespace graspscope::sessions
