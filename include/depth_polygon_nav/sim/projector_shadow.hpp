// The Kinect's structured-light shadow: its IR projector sits a baseline to the right of the IR camera
// (optical +x), so surfaces the camera sees but the projector cannot light (just left of every foreground
// edge in the image) get no pattern and therefore no depth.
#pragma once

#include "depth_polygon_nav/perception/camera_model.hpp"
#include "depth_polygon_nav/sim/depth_renderer.hpp"

namespace depth_polygon_nav::sim {

/// The projector's pose: the camera's optical frame shifted by `baseline` along its x axis.
Eigen::Isometry3d projectorPose(const Eigen::Isometry3d& world_T_optical, double baseline);

/// Marks as unseen (depth +inf, label kNoHitLabel) every pixel of `view` whose surface point is hidden from
/// the projector, given `projector_view` rendered from projectorPose() with the same camera model. Points
/// outside the projector's image count as lit (its field of view is wider than the camera's). Returns the
/// number of pixels shadowed.
size_t applyProjectorShadow(IdealDepth& view, const IdealDepth& projector_view, const CameraModel& camera,
                            double baseline);

}  // namespace depth_polygon_nav::sim
