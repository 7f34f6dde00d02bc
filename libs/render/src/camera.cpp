#include "vdt/render/camera.hpp"

#include <cmath>

namespace vdt::render {

std::string to_string(Viewpoint v) {
  switch (v) {
    case Viewpoint::chase: return "chase";
    case Viewpoint::cockpit: return "cockpit";
    case Viewpoint::ground: return "ground";
    case Viewpoint::top: return "top";
  }
  return "chase";
}

std::optional<Viewpoint> viewpoint_from(const std::string& name) {
  for (auto v : {Viewpoint::chase, Viewpoint::cockpit, Viewpoint::ground, Viewpoint::top})
    if (to_string(v) == name) return v;
  return std::nullopt;
}

Eigen::Matrix4d frustum_matrix(const Frustum& f) {
  Eigen::Matrix4d m = Eigen::Matrix4d::Zero();
  const double n = f.near_m, fa = f.far_m;
  m(0, 0) = 2.0 * n / (f.right - f.left);
  m(0, 2) = (f.right + f.left) / (f.right - f.left);
  m(1, 1) = 2.0 * n / (f.top - f.bottom);
  m(1, 2) = (f.top + f.bottom) / (f.top - f.bottom);
  m(2, 2) = -(fa + n) / (fa - n);
  m(2, 3) = -2.0 * fa * n / (fa - n);
  m(3, 2) = -1.0;
  return m;
}

Eigen::Matrix4d look_at(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d f = (target - eye).normalized();
  Eigen::Vector3d s = f.cross(up);
  if (s.norm() < 1e-9) s = f.unitOrthogonal();  // looking along up: any side will do
  s.normalize();
  const Eigen::Vector3d u = s.cross(f);
  Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
  m.block<1, 3>(0, 0) = s.transpose();
  m.block<1, 3>(1, 0) = u.transpose();
  m.block<1, 3>(2, 0) = -f.transpose();
  m(0, 3) = -s.dot(eye);
  m(1, 3) = -u.dot(eye);
  m(2, 3) = f.dot(eye);
  return m;
}

CameraPose camera_pose(Viewpoint v, const VehicleSnapshot& vehicle, const ViewSettings& settings) {
  const Eigen::Vector3d p = vehicle.position_ned_m;
  const Eigen::Matrix3d r = vehicle.attitude.normalized().toRotationMatrix();
  const double yaw = euler_of(vehicle.attitude).yaw;
  const Eigen::Vector3d heading(std::cos(yaw), std::sin(yaw), 0.0);
  CameraPose c;
  switch (v) {
    case Viewpoint::chase:
      c.position = p - settings.chase_distance_m * heading + Eigen::Vector3d(0, 0, -settings.chase_height_m);
      c.forward = (p - c.position).normalized();
      c.up = -Eigen::Vector3d::UnitZ();
      break;
    case Viewpoint::cockpit:
      c.position = p + r * Eigen::Vector3d(0.62, 0.0, -0.10);  // just above the nose
      c.forward = r * Eigen::Vector3d::UnitX();
      c.up = r * -Eigen::Vector3d::UnitZ();
      break;
    case Viewpoint::ground:
      c.position = settings.ground_observer_ned_m;
      c.forward = (p - c.position).norm() > 1e-6 ? Eigen::Vector3d((p - c.position).normalized()) : Eigen::Vector3d::UnitX();
      c.up = -Eigen::Vector3d::UnitZ();
      break;
    case Viewpoint::top:
      c.position = Eigen::Vector3d(p.x(), p.y(), -settings.top_height_m);
      c.forward = Eigen::Vector3d::UnitZ();
      c.up = Eigen::Vector3d::UnitX();  // north at the top of the map
      break;
  }
  return c;
}

CameraPose apply_head_pose(const CameraPose& camera, const HeadPose& head) {
  const Eigen::Vector3d forward = camera.forward.normalized();
  const Eigen::Vector3d right = forward.cross(camera.up).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  // A WebXR vector (x right, y up, z back) in the camera's NED frame.
  const auto to_world = [&](const Eigen::Vector3d& v) { return Eigen::Vector3d(v.x() * right + v.y() * up - v.z() * forward); };
  const Eigen::Quaterniond q = head.orientation.normalized();
  CameraPose c;
  c.position = camera.position + to_world(head.position_m);
  c.forward = to_world(q * Eigen::Vector3d(0, 0, -1)).normalized();
  c.up = to_world(q * Eigen::Vector3d(0, 1, 0)).normalized();
  return c;
}

bool follows_head(Viewpoint v) { return v != Viewpoint::top; }

namespace {

EyeView eye(const CameraPose& pose, const Eigen::Vector3d& position, const Frustum& f) {
  EyeView e;
  e.position = position;
  e.view = look_at(position, position + pose.forward, pose.up);
  e.frustum = f;
  e.projection = frustum_matrix(f);
  return e;
}

}  // namespace

EyeView mono_view(const CameraPose& pose, const ViewSettings& settings, int width, int height) {
  Frustum f;
  f.near_m = settings.near_m;
  f.far_m = settings.far_m;
  f.top = settings.near_m * std::tan(settings.vertical_fov_rad / 2.0);
  f.bottom = -f.top;
  f.right = f.top * width / height;
  f.left = -f.right;
  EyeView e = eye(pose, pose.position, f);
  e.width = width;
  e.height = height;
  return e;
}

std::vector<EyeView> stereo_views(const CameraPose& pose, const ViewSettings& settings, const StereoSettings& stereo,
                                  int eye_width, int eye_height) {
  const Eigen::Vector3d right = pose.forward.cross(pose.up).normalized();
  const double top = settings.near_m * std::tan(settings.vertical_fov_rad / 2.0);
  const double half_width = top * eye_width / eye_height;
  // Both frustums frame the same window on the zero-parallax plane, centred between the eyes.
  const double shift = 0.5 * stereo.ipd_m * settings.near_m / stereo.convergence_m;
  std::vector<EyeView> eyes;
  for (int side : {-1, 1}) {  // left, right
    Frustum f;
    f.near_m = settings.near_m;
    f.far_m = settings.far_m;
    f.top = top;
    f.bottom = -top;
    f.left = -half_width - side * shift;
    f.right = half_width - side * shift;
    EyeView e = eye(pose, pose.position + side * 0.5 * stereo.ipd_m * right, f);
    e.x = side < 0 ? 0 : eye_width;
    e.width = eye_width;
    e.height = eye_height;
    eyes.push_back(e);
  }
  return eyes;
}

}  // namespace vdt::render
