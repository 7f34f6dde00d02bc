// Viewpoints and projections. Cameras live in the NED world; a view matrix maps NED to GL eye space (x right,
// y up, looking down -z). Stereo uses two parallel cameras offset by +-IPD/2 with asymmetric (off-axis)
// frustums that share one zero-parallax plane, never toed-in cameras (vertical parallax, eyestrain).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "vdt/render/scene_state.hpp"

namespace vdt::render {

enum class Viewpoint { chase, cockpit, ground, top };
std::string to_string(Viewpoint v);
std::optional<Viewpoint> viewpoint_from(const std::string& name);

// A frustum at the near plane (glFrustum's l, r, b, t, n, f).
struct Frustum {
  double left = -1, right = 1, bottom = -1, top = 1, near_m = 0.1, far_m = 2000.0;
};

Eigen::Matrix4d frustum_matrix(const Frustum& f);
Eigen::Matrix4d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up);

// A camera pose in NED: position and the three axes of the view.
struct CameraPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitX();
  Eigen::Vector3d up = -Eigen::Vector3d::UnitZ();
};

struct ViewSettings {
  double vertical_fov_rad = 1.0;      // of one eye
  double near_m = 0.1;
  double far_m = 2000.0;
  double chase_distance_m = 6.0;
  double chase_height_m = 2.0;
  Eigen::Vector3d ground_observer_ned_m{-25.0, -25.0, -1.7};  // a person standing beside the field
  double top_height_m = 60.0;
};

// Where the camera is for a viewpoint, looking at (or from) the vehicle.
CameraPose camera_pose(Viewpoint v, const VehicleSnapshot& vehicle, const ViewSettings& settings);

// A headset's pose in its WebXR reference space (x right, y up, z towards the back of the head; metres), as the
// page reads it from XRViewerPose.transform. The renderer turns the viewpoint's camera by it: looking straight
// ahead in the headset is the viewpoint's own direction, the head's offset moves the eyes in the camera's frame.
struct HeadPose {
  Eigen::Quaterniond orientation = Eigen::Quaterniond::Identity();  // unit
  Eigen::Vector3d position_m = Eigen::Vector3d::Zero();
};

// The camera turned and moved by the headset: forward = the head's -z, up = its +y, both in the camera's frame.
CameraPose apply_head_pose(const CameraPose& camera, const HeadPose& head);
// The map (top) stays north-up whatever the head does; every other viewpoint follows the head.
bool follows_head(Viewpoint v);

struct StereoSettings {
  double ipd_m = 0.063;
  double convergence_m = 10.0;  // distance of the zero-parallax plane
};

struct EyeView {
  Eigen::Matrix4d view = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d projection = Eigen::Matrix4d::Identity();
  Frustum frustum;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int x = 0, y = 0, width = 0, height = 0;  // viewport in the frame, pixels from the top-left
};

// One eye covering the whole frame.
EyeView mono_view(const CameraPose& pose, const ViewSettings& settings, int width, int height);
// Left eye on the left half, right eye on the right half of a frame of 2 x eye_width by eye_height.
std::vector<EyeView> stereo_views(const CameraPose& pose, const ViewSettings& settings, const StereoSettings& stereo,
                                  int eye_width, int eye_height);

}  // namespace vdt::render
