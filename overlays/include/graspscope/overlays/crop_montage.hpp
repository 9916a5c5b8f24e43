// Aligned grasp crops side by side (thesis Figure 5.2): each 32 x 32 crop enlarged with nearest
// pixels, gray_r over its own depth range, captioned (grasp id, class, E). PNG, drawn with cairo.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>
#include <vector>

namespace graspscope::overlays {

// crops: float32 square depth crops (metres), one caption each, under a title line. At most
// `columns` per row; an empty crop leaves its cell blank (a row that has fewer).
void write_crop_montage(const std::vector<cv::Mat>& crops, const std::vector<std::string>& captions,
                        const std::string& title, const std::filesystem::path& png, int columns = 8,
                        int zoom = 4);

}  // namespace graspscope::overlays
