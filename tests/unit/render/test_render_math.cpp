// libs/render without GL: the frame code through JPEG, stereo frustums, viewpoints, the KP-2 mesh from the
// geometry file, rotor tilt, lens maps, the latest-frame slot, trails.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cmath>
#include <numbers>

#include "vdt/render/camera.hpp"
#include "vdt/render/frame_code.hpp"
#include "vdt/render/jpeg_encoder.hpp"
#include "vdt/render/latest_slot.hpp"
#include "vdt/render/lens_warp.hpp"
#include "vdt/render/vehicle_model.hpp"
#include "vdt/render/world_model.hpp"

using namespace vdt::render;

namespace {

Eigen::Vector3d project(const EyeView& e, const Eigen::Vector3d& p) {
  const Eigen::Vector4d c = e.projection * e.view * p.homogeneous();
  return c.head<3>() / c.w();
}

}  // namespace

TEST(FrameCode, SurvivesJpegAtQuality50InEveryCorner) {
  cv::Mat img(540, 960, CV_8UC4);
  cv::randu(img, cv::Scalar::all(0), cv::Scalar::all(255));  // noise around the code: the worst background
  const FrameCode code{0xDEADBEEF, 1'766'000'000'123'456};
  draw_frame_code(img, code);
  JpegEncoder enc(50);
  std::string jpeg;
  enc.encode(img, jpeg);
  const cv::Mat back = decode_jpeg_rgba(jpeg);
  const auto read = read_frame_code(back);
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(*read, code);
}

TEST(FrameCode, DamagedCodeIsRefusedByTheCrc) {
  cv::Mat img(64, 256, CV_8UC3, cv::Scalar::all(0));
  draw_frame_code(img, {42, 1234567});
  EXPECT_TRUE(read_frame_code(img).has_value());
  img(cv::Rect(8 * 5, 0, 8, 8)).setTo(cv::Scalar::all(255 - img.at<cv::Vec3b>(4, 44)[0]));  // flip one bit
  EXPECT_FALSE(read_frame_code(img).has_value());
  cv::Mat blank(64, 256, CV_8UC3, cv::Scalar::all(0));
  blank.setTo(cv::Scalar::all(255));
  EXPECT_FALSE(read_frame_code(blank).has_value());
  cv::Mat tiny(16, 16, CV_8UC3);
  EXPECT_THROW(draw_frame_code(tiny, {1, 1}), std::invalid_argument);
}

TEST(Stereo, EyesAreParallelOffsetByTheIpdWithAsymmetricFrustums) {
  CameraPose pose;
  pose.position = {0, 0, -10};
  pose.forward = {1, 0, 0};
  pose.up = {0, 0, -1};
  ViewSettings vs;
  StereoSettings st{0.064, 8.0};
  const auto eyes = stereo_views(pose, vs, st, 480, 540);
  ASSERT_EQ(eyes.size(), 2u);
  // Offset along the right vector (east here), by IPD in total.
  EXPECT_NEAR((eyes[1].position - eyes[0].position).norm(), 0.064, 1e-12);
  EXPECT_NEAR(eyes[1].position.y() - eyes[0].position.y(), 0.064, 1e-12);
  // Off-axis: the left eye's frustum is shifted right, the right eye's left, mirror images.
  EXPECT_GT(eyes[0].frustum.right, -eyes[0].frustum.left);
  EXPECT_NEAR(eyes[0].frustum.left, -eyes[1].frustum.right, 1e-12);
  // Parallel cameras: both views have the same rotation (no toe-in).
  const Eigen::Matrix3d r0 = eyes[0].view.block<3, 3>(0, 0), r1 = eyes[1].view.block<3, 3>(0, 0);
  EXPECT_TRUE(r0.isApprox(r1));
  // A point on the zero-parallax plane lands at the same place in both eyes; a far one shows positive parallax.
  const Eigen::Vector3d on_plane = pose.position + Eigen::Vector3d(8.0, 0.3, 0.2);
  EXPECT_NEAR(project(eyes[0], on_plane).x(), project(eyes[1], on_plane).x(), 1e-9);
  EXPECT_NEAR(project(eyes[0], on_plane).y(), project(eyes[1], on_plane).y(), 1e-9);  // no vertical parallax
  const Eigen::Vector3d far = pose.position + Eigen::Vector3d(100.0, 0.0, 0.0);
  EXPECT_LT(project(eyes[0], far).x(), project(eyes[1], far).x());
  EXPECT_EQ(eyes[0].x, 0);
  EXPECT_EQ(eyes[1].x, 480);
}

TEST(Viewpoints, EachLooksAtTheVehicle) {
  VehicleSnapshot v;
  v.valid = true;
  v.position_ned_m = {10, 5, -20};
  v.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()));  // east
  ViewSettings vs;
  for (auto vp : {Viewpoint::chase, Viewpoint::ground, Viewpoint::top}) {
    const auto pose = camera_pose(vp, v, vs);
    const auto eye = mono_view(pose, vs, 1280, 720);
    const auto ndc = project(eye, v.position_ned_m);
    EXPECT_NEAR(ndc.x(), 0.0, 1e-9) << to_string(vp);
    EXPECT_NEAR(ndc.y(), 0.0, 1e-9) << to_string(vp);
  }
  const auto chase = camera_pose(Viewpoint::chase, v, vs);
  EXPECT_LT(chase.position.y(), v.position_ned_m.y());  // behind a vehicle flying east
  const auto cockpit = camera_pose(Viewpoint::cockpit, v, vs);
  EXPECT_NEAR(cockpit.forward.y(), 1.0, 1e-9);
  EXPECT_EQ(viewpoint_from("top"), Viewpoint::top);
  EXPECT_FALSE(viewpoint_from("sideways").has_value());
}

TEST(VehicleModel, BuiltFromTheGeometryFile) {
  const auto g = vdt::geometry::Geometry::load_file(std::string(VDT_SOURCE_DIR) + "/config/vehicles/kp2-geometry.yaml");
  const auto m = build_vehicle_model(g);
  ASSERT_EQ(m.rotors.size(), 4u);
  EXPECT_GT(m.airframe.triangle_count(), 1000u);
  // The wings span 2 m (the geometry's reference), the fuselage is 1.4 m long.
  EXPECT_NEAR(m.airframe.max_corner().y() - m.airframe.min_corner().y(), g.reference().span_m, 0.02);
  EXPECT_NEAR(m.airframe.max_corner().x() - m.airframe.min_corner().x(), 1.4, 0.1);
  EXPECT_NEAR(m.rotors[0].radius_m, 0.1905, 1e-9);
  EXPECT_TRUE(m.rotors[0].tilting);
  EXPECT_FALSE(m.rotors[1].tilting);
}

TEST(VehicleModel, FrontRotorsTiltFromUpToForward) {
  RotorPart tilting{{0.5, 0.45, 0}, 0.19, true, 1};
  RotorPart fixed{{-0.5, 0.45, 0}, 0.19, false, 1};
  const Eigen::Vector3d thrust = -Eigen::Vector3d::UnitZ();
  EXPECT_TRUE((rotor_orientation(tilting, std::numbers::pi / 2, 0) * thrust).isApprox(thrust));
  EXPECT_TRUE((rotor_orientation(tilting, 0.0, 0) * thrust).isApprox(Eigen::Vector3d::UnitX(), 1e-12));
  EXPECT_TRUE((rotor_orientation(fixed, 0.0, 0) * thrust).isApprox(thrust));
  // Spinning turns the blades about the thrust axis and leaves the axis alone.
  const Eigen::Matrix3d r = rotor_orientation(tilting, 0.3, 1.0);
  EXPECT_TRUE((r * thrust).isApprox(rotor_orientation(tilting, 0.3, 0.0) * thrust, 1e-12));
  EXPECT_FALSE((r * Eigen::Vector3d::UnitX()).isApprox(rotor_orientation(tilting, 0.3, 0.0) * Eigen::Vector3d::UnitX()));
}

TEST(World, FlatFieldHillsBuildingsOffTheSquare) {
  const auto spec = default_world();
  EXPECT_EQ(terrain_height_m(spec, 10, -20), 0.0);
  double highest = 0;
  for (double n = -300; n <= 300; n += 10) highest = std::max(highest, terrain_height_m(spec, n, 250));
  EXPECT_GT(highest, 1.0);
  for (const auto& b : spec.buildings)
    EXPECT_TRUE(std::abs(b.center_ne_m.x()) - b.size_m.x() / 2 > 30 || std::abs(b.center_ne_m.y()) - b.size_m.y() / 2 > 30);
  const auto w = build_world_model(spec);
  EXPECT_GT(w.solid.triangle_count(), 2u * 48 * 48);
  EXPECT_FALSE(w.lines.vertices.empty());
}

TEST(LensWarp, CentreStaysCornersSampleFartherOut) {
  const LensWarp warp({480, 540}, 2, LensDistortion{});
  const auto c = warp.source_of(240, 270);
  EXPECT_NEAR(c.x, 240.0, 0.6);
  EXPECT_NEAR(c.y, 270.0, 0.6);
  const auto right_eye_centre = warp.source_of(720, 270);
  EXPECT_NEAR(right_eye_centre.x, 720.0, 0.6);
  // Barrel: 100 px out (r = 0.35 in tan-angle units) samples 1 + k1 r^2 + k2 r^4 = 1.056 times as far.
  EXPECT_NEAR(warp.source_of(240 + 100, 270).x - 240, 100 * 1.056, 1.0);
  EXPECT_LT(warp.source_of(470, 270).x, 0);  // beyond the eye's own half: black, never the other eye
  cv::Mat src(540, 960, CV_8UC4, cv::Scalar(10, 20, 30, 255)), dst;
  warp.apply(src, dst);
  EXPECT_EQ(dst.size(), src.size());
  EXPECT_EQ(dst.at<cv::Vec4b>(270, 240), cv::Vec4b(10, 20, 30, 255));
  cv::Mat wrong(100, 100, CV_8UC4);
  EXPECT_THROW(warp.apply(wrong, dst), std::invalid_argument);
}

TEST(LatestSlot, ASlowConsumerGetsTheNewestAndDropsAreCounted) {
  LatestSlot<int> slot;
  for (int i = 0; i < 5; ++i) slot.put(std::make_shared<const int>(i));
  auto v = slot.take();
  ASSERT_TRUE(v);
  EXPECT_EQ(*v, 4);
  EXPECT_EQ(slot.dropped(), 4u);
  EXPECT_FALSE(slot.take());
}

TEST(Trail, KeepsSpacingAndLength) {
  Trail t(1.0, 5);
  for (int i = 0; i < 100; ++i) t.add({i * 0.25, 0, 0});
  EXPECT_EQ(t.points().size(), 5u);
  EXPECT_NEAR(t.points().back().x() - t.points().front().x(), 4.0, 1e-9);
  t.add({std::nan(""), 0, 0});
  EXPECT_EQ(t.points().size(), 5u);
}

TEST(HeadPose, IdentityKeepsTheCameraAndATurnLeftLooksLeft) {
  CameraPose c;  // at the origin looking north, up is -z (NED)
  c.position = {1, 2, -3};
  const auto same = apply_head_pose(c, HeadPose{});
  EXPECT_LT((same.forward - c.forward).norm(), 1e-12);
  EXPECT_LT((same.up - c.up).norm(), 1e-12);
  EXPECT_LT((same.position - c.position).norm(), 1e-12);
  // WebXR: +40 degrees about y (up) turns the head to the left; left of north is west (-east).
  HeadPose h;
  h.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(40.0 * std::numbers::pi / 180, Eigen::Vector3d::UnitY()));
  h.position_m = {0.1, 0.2, -0.3};  // right, up, forward
  const auto turned = apply_head_pose(c, h);
  EXPECT_NEAR(turned.forward.x(), std::cos(40.0 * std::numbers::pi / 180), 1e-9);
  EXPECT_NEAR(turned.forward.y(), -std::sin(40.0 * std::numbers::pi / 180), 1e-9);
  EXPECT_NEAR(turned.forward.z(), 0.0, 1e-9);
  EXPECT_LT((turned.up - c.up).norm(), 1e-9);
  EXPECT_LT((turned.position - Eigen::Vector3d(1 + 0.3, 2 + 0.1, -3 - 0.2)).norm(), 1e-9);
  // Looking up (pitch +30 degrees about x): the forward vector climbs (NED: z negative).
  h = HeadPose{};
  h.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(30.0 * std::numbers::pi / 180, Eigen::Vector3d::UnitX()));
  EXPECT_NEAR(apply_head_pose(c, h).forward.z(), -0.5, 1e-9);
  EXPECT_TRUE(follows_head(Viewpoint::cockpit));
  EXPECT_TRUE(follows_head(Viewpoint::chase));
  EXPECT_FALSE(follows_head(Viewpoint::top));
}
