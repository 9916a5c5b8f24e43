// Aligned grasp crops side by side (thesis Figure 5.2): each 32 x 32 crop enlarged with nearest
// pixels, gray_r over its own depth range, labelled with its grasp id. PNG, drawn with cairo.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <vector>

namespace graspscope::overlays {

// crops: float32 square depth crops (metres); ids label them. At most `columns` per row.
void write_crop_montage(const std::vector<cv::Mat>& crops, const std::vector<int>& ids,
                        const std::filesystem::path& png, int columns = 8, int zoom = 4);

}  // namespace graspscope::overlays
