// Quality classes and expected quality (thesis section 5.2). A scorer gives each grasp a
// distribution p over K ordered classes with values z_k = k / (K - 1): six classes
// {0, 0.2, ..., 1} for the thesis's models (class 0 "failure": in collision or no force
// closure), two {0, 1} for binary GQ-CNN models, where E is p(positive). Expected quality
// E = sum_k p_k z_k (eq. 5.2); network logits become p by the soft-max (eq. 5.1).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "graspscope/sessions/export.hpp"

namespace graspscope::sessions {

inline constexpr int kQualityClasses = 6;

// z_k = k / (K - 1) for K >= 2 classes.
GRASPSCOPE_SESSIONS_API std::vector<double> class_values(int classes);

// Numerically stable soft-max (eq. 5.1).
GRASPSCOPE_SESSIONS_API std::vector<double> softmax(std::span<const double> logits);

struct Quality {
  std::vector<double> p;  // one probability per class, summing to 1
  double expected = 0.0;  // E = sum_k p_k z_k (eq. 5.2)
  int most_likely = 0;    // argmax_k p_k, the lower class on ties
};

// p must be non-negative with a positive sum; it is normalised. Error naming source otherwise.
GRASPSCOPE_SESSIONS_API Quality quality_from_distribution(std::vector<double> p,
                                                          const std::string& source);

// What a model's per-grasp output vector holds: logits (soft-max applied, eq. 5.1) or class
// probabilities (checked and renormalised).
enum class ModelOutputs { kLogits, kProbabilities };
// "logits", "probabilities"
GRASPSCOPE_SESSIONS_API const char* model_outputs_name(ModelOutputs outputs);
GRASPSCOPE_SESSIONS_API ModelOutputs parse_model_outputs(const std::string& text,
                                                         const std::string& source);
GRASPSCOPE_SESSIONS_API Quality quality_from_outputs(std::span<const double> values,
                                                     ModelOutputs outputs,
                                                     const std::string& source);

// Bin edges over a grasp metric for classes 1 .. K - 1: a metric of 0 (or a collision) is class
// 0; a positive metric m is class 1 + (the number of edges <= m). K - 2 ascending positive edges.
struct GRASPSCOPE_SESSIONS_API MetricBins {
  std::vector<double> edges;
  int classes() const { return static_cast<int>(edges.size()) + 2; }
  int class_of(double metric, bool in_collision) const;
  // Error naming source when the edges are not ascending, positive and finite, or too few.
  void validate(const std::string& source) const;
};

// The defaults for the Ferrari-Canny epsilon with six classes: the top class is Dex-Net's
// positive (epsilon >= 0.002), the four below split (0, 0.002) evenly; with soft fingers and
// the default torque scale a parallel-jaw epsilon rarely exceeds ~0.002 (docs/formats.md).
GRASPSCOPE_SESSIONS_API MetricBins default_epsilon_bins();

}  // namespace graspscope::sessions
