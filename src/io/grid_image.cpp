#include "depth_polygon_nav/io/grid_image.hpp"

#include <opencv2/imgcodecs.hpp>

#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::io {

cv::Mat gridImage(const GridWindow& window, const std::vector<int8_t>& fused, const std::vector<int8_t>* laser) {
  cv::Mat img(window.height, window.width, CV_8UC3);
  for (int y = 0; y < window.height; ++y)
    for (int x = 0; x < window.width; ++x) {
      const size_t i = window.index(Cell(x, y));
      const int8_t s = i < fused.size() ? fused[i] : int8_t(-1);
      cv::Vec3b c = s < 0 ? cv::Vec3b(128, 128, 128) : s >= 50 ? cv::Vec3b(0, 0, 0) : cv::Vec3b(255, 255, 255);
      if (s >= 50 && laser && i < laser->size() && (*laser)[i] < 50) c = cv::Vec3b(0, 0, 230);
      img.at<cv::Vec3b>(window.height - 1 - y, x) = c;  // image rows go down, world y goes up
    }
  return img;
}

void writeGridImage(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception& e) {
    throw FileError("cannot write '" + path + "': " + e.what());
  }
  if (!ok) throw FileError("cannot write '" + path + "'");
}

}  // namespace depth_polygon_nav::io
