// Grey PNG images (gqcnn's segmentation masks) decoded by libpng, without OpenCV's image codecs:
// those pull about 125 shared libraries (GDAL and its own) into the start of every process.
#pragma once

#include <filesystem>
#include <opencv2/core/mat.hpp>

namespace graspscope::render {

// The image of a grey PNG file as 16-bit pixel values (CV_16UC1): 16-bit files as they are,
// 8-bit files as 0..255 (1-, 2- and 4-bit files scaled to 0..255), any gamma or transparency
// chunk ignored. Error naming the file when it is not a readable grey PNG of at most
// max_pixels pixels (checked before anything is decoded).
cv::Mat read_grey_png(const std::filesystem::path& path, std::size_t max_pixels);

}  // namespace graspscope::render
