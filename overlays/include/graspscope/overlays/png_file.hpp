// PNG files of 8-bit images through cairo (already the figure back end), so that writing a PNG
// does not pull in OpenCV's image codecs and their ~120 shared libraries at start-up.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>
#include <string>

#include "graspscope/overlays/export.hpp"

namespace graspscope::overlays {

// image: H x W 8-bit BGR (CV_8UC3) or grey (CV_8UC1): the bytes of its PNG file; Error for an
// image of more than 32767 px a side.
GRASPSCOPE_OVERLAYS_API std::string png_bytes(const cv::Mat& image);

// The same, written atomically; error naming the file for an image too large to write.
GRASPSCOPE_OVERLAYS_API void write_png(const cv::Mat& image, const std::filesystem::path& path);

// The PNG file scaled down (never up) to at most max_width px wide, as the bytes of a PNG: the
// thumbnails a batch report embeds. Error naming the file when it is not a readable PNG.
GRASPSCOPE_OVERLAYS_API std::string png_thumbnail(const std::filesystem::path& png, int max_width);

}  // namespace graspscope::overlays
