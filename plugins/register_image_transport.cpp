// image_transport plugins exported to pluginlib (declared in image_transport_plugins.xml). A library of its
// own: image_transport loads it into every process that subscribes to an image, so it carries nothing else.
#include <pluginlib/class_list_macros.hpp>

#include "depth_polygon_nav/ros/compressed_depth_subscriber.hpp"

PLUGINLIB_EXPORT_CLASS(depth_polygon_nav::CompressedDepthSubscriber, image_transport::SubscriberPlugin)
