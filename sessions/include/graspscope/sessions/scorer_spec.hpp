// Which scorer gives grasps their quality distributions, and its settings: the analytic robust
// Ferrari-Canny metric, an ONNX network on depth crops, or a predictions file by grasp id. A
// session's scorer and compare sections, and `score`'s options, are one of these.
#pragma once

#include <filesystem>
#include <string>

#include "graspscope/sessions/analytic_scorer.hpp"
#include "graspscope/sessions/export.hpp"
#include "graspscope/sessions/network_scorer.hpp"

namespace graspscope::sessions {

enum class ScorerKind { kAnalytic, kOnnx, kPredictions };
// "analytic", "onnx", "predictions"
GRASPSCOPE_SESSIONS_API const char* scorer_kind_name(ScorerKind kind);

struct GRASPSCOPE_SESSIONS_API ScorerSpec {
  std::string name;  // in figures and reports; empty: the kind
  ScorerKind kind = ScorerKind::kAnalytic;
  AnalyticScorerOptions analytic;  // its gripper is the session's
  std::filesystem::path model;     // onnx
  NetworkOptions network;
  std::filesystem::path predictions;  // predictions: .npy/.csv by grasp id
  ModelOutputs prediction_outputs = ModelOutputs::kProbabilities;
  std::string display_name() const;  // name, or the kind
};

}  // namespace graspscope::sessions
