// image_transport subscriber plugin "compressedDepth" (Debian has no image_transport_plugins): subscribes to
// <base topic>/compressedDepth (sensor_msgs/CompressedImage, the compressed_depth_image_transport format) and
// hands the subscriber plain sensor_msgs/Image depth frames (16UC1 millimetres or 32FC1 metres). A frame that
// does not decode is logged (throttled) and dropped. Select it with the subscriber's ~image_transport param.
#pragma once

#include <image_transport/simple_subscriber_plugin.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <string>

#include "depth_polygon_nav/perception/compressed_depth.hpp"

namespace depth_polygon_nav {

namespace ros_conv {
/// Decodes a compressedDepth message into a depth image with its header; throws InputError.
sensor_msgs::ImagePtr fromCompressedDepth(const sensor_msgs::CompressedImage& msg);
/// Encodes a 16UC1/mono16/32FC1 depth image as compressedDepth (recorded bags, tests); throws InputError.
sensor_msgs::CompressedImage toCompressedDepth(const sensor_msgs::Image& image,
                                               const CompressedDepthOptions& options = {});
}  // namespace ros_conv

class CompressedDepthSubscriber : public image_transport::SimpleSubscriberPlugin<sensor_msgs::CompressedImage> {
 public:
  std::string getTransportName() const override { return "compressedDepth"; }

 protected:
  void internalCallback(const sensor_msgs::CompressedImageConstPtr& msg, const Callback& user_cb) override;
};

}  // namespace depth_polygon_nav
