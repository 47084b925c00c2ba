# (Named Stamped because the C++ message type would otherwise clash with the core struct ViewFootprint.)
# Where one depth frame saw the ground (see core/depth_projection.hpp, ViewFootprint): per sampled bearing,
# the horizontal range interval [near, far] from the apex that was observed. The far end stops just behind the
# nearest obstacle of that bearing, so points hidden behind it are not in view. Metres and radians, in the
# header's frame (the world frame); the stamp equals that of the frame's obstacle_points cloud.
std_msgs/Header header
geometry_msgs/Point apex      # camera position projected on the ground (z unused)
float64 centre_bearing        # rad, header frame; `bearings` are relative to it
float64[] bearings            # increasing, relative to centre_bearing
float64[] near                # one per bearing
float64[] far                 # one per bearing; far <= near: nothing seen along that bearing
