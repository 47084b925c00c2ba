# Where one depth frame saw the ground plane (see core/depth_projection.hpp, ViewFootprint).
# Per bearing (rad, relative to centre_bearing, increasing) the horizontal range interval [near, far] (m)
# from apex that the camera observed; far stops just behind the nearest obstacle of that bearing.
std_msgs/Header header
geometry_msgs/Point apex
float64 centre_bearing
float64[] bearings
float64[] near
float64[] far
