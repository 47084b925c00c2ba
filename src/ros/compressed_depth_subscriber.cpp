#include "depth_polygon_nav/ros/compressed_depth_subscriber.hpp"

#include <ros/console.h>

#include <boost/make_shared.hpp>

#include "depth_polygon_nav/common/errors.hpp"
#include "depth_polygon_nav/ros/conversions.hpp"

namespace depth_polygon_nav {

sensor_msgs::ImagePtr ros_conv::fromCompressedDepth(const sensor_msgs::CompressedImage& msg) {
  DepthImage decoded = decodeCompressedDepth(msg.format, msg.data);
  auto image = boost::make_shared<sensor_msgs::Image>();
  image->header = msg.header;
  image->encoding = decoded.encoding;
  image->width = decoded.width;
  image->height = decoded.height;
  image->step = static_cast<uint32_t>(decoded.step());
  image->is_bigendian = 0;
  image->data = std::move(decoded.data);
  return image;
}

sensor_msgs::CompressedImage ros_conv::toCompressedDepth(const sensor_msgs::Image& image,
                                                         const CompressedDepthOptions& options) {
  CompressedDepth encoded = encodeCompressedDepth(toDepthView(image), options);
  sensor_msgs::CompressedImage msg;
  msg.header = image.header;
  msg.format = std::move(encoded.format);
  msg.data = std::move(encoded.data);
  return msg;
}

void CompressedDepthSubscriber::internalCallback(const sensor_msgs::CompressedImageConstPtr& msg,
                                                 const Callback& user_cb) {
  sensor_msgs::ImagePtr image;
  try {
    image = ros_conv::fromCompressedDepth(*msg);
  } catch (const InputError& e) {
    ROS_ERROR_THROTTLE(5.0, "%s: compressedDepth frame at %.3f dropped: %s", getTopic().c_str(),
                       msg->header.stamp.toSec(), e.what());
    return;
  }
  user_cb(image);
}

}  // namespace depth_polygon_nav
