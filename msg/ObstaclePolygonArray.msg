# The polygon model of the world at one time.
std_msgs/Header header
ObstaclePolygon[] polygons
