// Occupancy grids as pictures: one pixel per cell, world +y up.
#pragma once

#include <opencv2/core.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "depth_polygon_nav/grid/rolling_grid.hpp"

namespace depth_polygon_nav::io {

/// BGR image of fused cell states (-1/0/100): unknown grey, free white, occupied black; cells occupied in
/// `fused` but not in `laser` (when given, same window) red, so what only the Kinect found stands out.
cv::Mat gridImage(const GridWindow& window, const std::vector<int8_t>& fused,
                  const std::vector<int8_t>* laser = nullptr);
/// Writes it (PNG by the extension); throws FileError when the file cannot be written.
void writeGridImage(const std::string& path, const cv::Mat& image);

}  // namespace depth_polygon_nav::io
