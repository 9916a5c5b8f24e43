// What the viewer's page draws, as JSON and PNG bytes: the same answers whether `graspscope
// serve` sends them or a report.html embeds them.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

#include "graspscope/export/confusion_samples_file.hpp"
#include "graspscope/export/export.hpp"
#include "graspscope/export/saved_session.hpp"

namespace graspscope::exporting {

// A depth image (H x W float32 metres) as an H x W PNG, pixel for pixel: the depth figures'
// gray_r (near is light) over the finite positive depths' range, mapped onto the middle of the
// map so that overlays stand out; no-return pixels in the no-return colour.
GRASPSCOPE_EXPORT_API std::string depth_view_png(const cv::Mat& depth);

// A colour map (overlays::Colormap::names()) as its 256 entries, "#rrggbb".
GRASPSCOPE_EXPORT_API nlohmann::json colormap_view_json(const std::string& name);

// A figure the page shows as it is: its file's name, its caption and where the page finds it.
struct ViewFigure {
  std::string file, caption, src;
  double width_in = 0, height_in = 0;  // the page as drawn, where known (0: not known)
};

// Where the page finds a session's images (URLs the server answers, or data: URIs in a report)
// and the session as run.
struct SessionViewFiles {
  std::string depth;  // depth_view_png of the session's depth image
  std::string color;  // color.png, empty when the session has none
  std::vector<ViewFigure> figures;
  std::string session_yaml;
};

// A session as the viewer draws it: the camera and gripper, every run of the CEM (the session's
// scorer, then the compared one) with each iteration's candidates {id, x, y, angle, width_px,
// depth, E, class, p, elite, outlier}, mixture components and rejected draws, and its best; the
// grasp function's grids (null where there is no depth) and peaks; the quality colour map's
// table; the sampler's summary, the seed, the warnings, the figures and the session as run.
GRASPSCOPE_EXPORT_API nlohmann::json session_view_json(const SavedSession& session,
                                                       const SessionViewFiles& files);

// The samples of one cell of a model's confusion matrix, items [first, first + count) of them:
// {"total", "items": [{"sample", "truth", "pred", "id" (with ids), "p" and "E" (with
// probabilities)}]}.
GRASPSCOPE_EXPORT_API nlohmann::json confusion_cell_json(const ConfusionSamples& samples,
                                                         std::size_t model, int truth, int pred,
                                                         std::size_t first, std::size_t count);

// The figures of a report as the page shows them: each file's name, its caption and src.
GRASPSCOPE_EXPORT_API nlohmann::json figures_json(const std::vector<ViewFigure>& figures);

}  // namespace graspscope::exporting
