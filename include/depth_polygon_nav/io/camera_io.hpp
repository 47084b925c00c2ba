// Camera intrinsics and depth images on disk, for the dpn tool and the tests.
#pragma once

#include <opencv2/core.hpp>
#include <string>

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/perception/depth_projection.hpp"

namespace depth_polygon_nav::io {

/// Reads the ROS camera_calibration YAML format (image_width, image_height, camera_matrix,
/// distortion_model, distortion_coefficients). Throws FileError naming the file and the missing key.
CameraModel readCameraInfoYaml(const std::string& path);
void writeCameraInfoYaml(const std::string& path, const CameraModel& camera, const std::string& name = "depth");

/// Reads a depth image: 16-bit PNG/TIFF in millimetres, or 32-bit float TIFF in metres.
/// Throws FileError for an unreadable file or any other pixel type.
cv::Mat readDepthImage(const std::string& path);
/// A view of a CV_16UC1 or CV_32FC1 matrix; throws InputError for other types.
DepthView depthView(const cv::Mat& image);

}  // namespace depth_polygon_nav::io
