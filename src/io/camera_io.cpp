#include "depth_polygon_nav/io/camera_io.hpp"

#include <yaml-cpp/yaml.h>

#include <opencv2/imgcodecs.hpp>
#include <fstream>
#include <sstream>

#include "depth_polygon_nav/io/json_io.hpp"

namespace depth_polygon_nav::io {

namespace {
YAML::Node need(const YAML::Node& root, const std::string& key, const std::string& path) {
  YAML::Node n = root[key];
  if (!n) throw FileError("'" + path + "': missing '" + key + "'");
  return n;
}

std::vector<double> matrixData(const YAML::Node& root, const std::string& key, const std::string& path) {
  YAML::Node data = need(root, key, path)["data"];
  if (!data || !data.IsSequence()) throw FileError("'" + path + "': '" + key + "' has no data list");
  try {
    return data.as<std::vector<double>>();
  } catch (const YAML::Exception&) {
    throw FileError("'" + path + "': '" + key + "' data is not a list of numbers");
  }
}

CameraModel cameraFromYaml(const YAML::Node& root, const std::string& path) {
  CameraModel c;
  try {
    c.width = need(root, "image_width", path).as<int>();
    c.height = need(root, "image_height", path).as<int>();
  } catch (const YAML::Exception&) {
    throw FileError("'" + path + "': image_width/image_height are not integers");
  }
  const std::vector<double> K = matrixData(root, "camera_matrix", path);
  if (K.size() != 9) throw FileError("'" + path + "': camera_matrix needs 9 values, got " + std::to_string(K.size()));
  c.fx = K[0];
  c.cx = K[2];
  c.fy = K[4];
  c.cy = K[5];
  if (root["distortion_model"]) c.distortion_model = root["distortion_model"].as<std::string>();
  if (root["distortion_coefficients"]) c.D = matrixData(root, "distortion_coefficients", path);
  try {
    c.validate();
  } catch (const InputError& e) {
    throw FileError("'" + path + "': " + e.what());
  }
  return c;
}
}  // namespace

CameraModel readCameraInfoYaml(const std::string& path) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw FileError("cannot open '" + path + "'");
  } catch (const YAML::Exception& e) {
    throw FileError("'" + path + "' is not valid YAML: " + e.what());
  }
  // Valid YAML of the wrong shape (a scalar or list at the top, a map where a value belongs) makes yaml-cpp
  // throw from any lookup or conversion; it is a bad file like any other.
  try {
    return cameraFromYaml(root, path);
  } catch (const YAML::Exception& e) {
    throw FileError("'" + path + "' is not a camera_info file: " + e.what());
  }
}

void writeCameraInfoYaml(const std::string& path, const CameraModel& c, const std::string& name) {
  std::ostringstream o;
  o.precision(10);
  o << "image_width: " << c.width << "\nimage_height: " << c.height << "\ncamera_name: " << name
    << "\ncamera_matrix:\n  rows: 3\n  cols: 3\n  data: [" << c.fx << ", 0, " << c.cx << ", 0, " << c.fy << ", " << c.cy
    << ", 0, 0, 1]\ndistortion_model: " << c.distortion_model
    << "\ndistortion_coefficients:\n  rows: 1\n  cols: " << c.D.size() << "\n  data: [";
  for (size_t i = 0; i < c.D.size(); ++i) o << (i ? ", " : "") << c.D[i];
  o << "]\nrectification_matrix:\n  rows: 3\n  cols: 3\n  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]\n"
    << "projection_matrix:\n  rows: 3\n  cols: 4\n  data: [" << c.fx << ", 0, " << c.cx << ", 0, 0, " << c.fy << ", "
    << c.cy << ", 0, 0, 0, 1, 0]\n";
  writeTextAtomically(path, o.str());
}

cv::Mat readDepthImage(const std::string& path) {
  if (!std::ifstream(path)) throw FileError("cannot read image '" + path + "'");  // before OpenCV warns about it
  cv::Mat img = cv::imread(path, cv::IMREAD_ANYDEPTH | cv::IMREAD_GRAYSCALE);
  if (img.empty()) throw FileError("cannot read image '" + path + "'");
  if (img.type() != CV_16UC1 && img.type() != CV_32FC1)
    throw FileError("'" + path + "' is not a 16-bit (mm) or 32-bit float (m) single-channel depth image");
  return img;
}

DepthView depthView(const cv::Mat& image) {
  DepthView v;
  if (image.type() == CV_16UC1) {
    v.encoding = DepthView::Encoding::kMillimetres16U;
  } else if (image.type() == CV_32FC1) {
    v.encoding = DepthView::Encoding::kMetres32F;
  } else {
    throw InputError("depth image must be 16UC1 (mm) or 32FC1 (m)");
  }
  v.width = image.cols;
  v.height = image.rows;
  v.data = image.data;
  v.step = image.step;
  return v;
}

}  // namespace depth_polygon_nav::io
