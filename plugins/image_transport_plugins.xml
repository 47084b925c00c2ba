<library path="lib/libdepth_polygon_nav_image_transport">
  <!-- image_transport looks subscribers up as image_transport/<transport>_sub. -->
  <class name="image_transport/compressedDepth_sub" type="depth_polygon_nav::CompressedDepthSubscriber"
         base_class_type="image_transport::SubscriberPlugin">
    <description>Subscribes to compressedDepth depth images (PNG or RVL payload, 16UC1 or quantised 32FC1, the
      compressed_depth_image_transport format) and delivers sensor_msgs/Image.</description>
  </class>
</library>
