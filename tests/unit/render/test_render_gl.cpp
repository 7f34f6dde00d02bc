// libs/render with GL: an EGL context on an explicit platform (llvmpipe here), the scene drawn offscreen and read
// back, the HUD, a whole frame through the pipeline with its code read back from the JPEG. Each viewpoint's frame
// is kept in the build tree (render-artefacts/) as a test artefact.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <filesystem>
#include <numbers>

#include "vdt/render/frame_pipeline.hpp"
#include "vdt/render/overlapped_pipeline.hpp"
#include "vdt/render/world_model.hpp"

using namespace vdt::render;

namespace {

SceneState flying_scene() {
  SceneState s;
  s.twin.valid = true;
  s.twin.stamp_ns = 1'766'000'000'000'000'000;
  s.twin.sequence = 777;
  s.twin.position_ned_m = {5, 3, -12};
  s.twin.attitude = Eigen::Quaterniond(Eigen::AngleAxisd(0.6, Eigen::Vector3d::UnitZ()) *
                                       Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  s.twin.front_tilt_rad = 0.8;
  s.twin.airspeed_mps = 8.5;
  s.twin.flight_mode = "VELOCITY";
  s.twin.vtol_phase = "MULTICOPTER";
  s.twin.armed = true;
  s.twin.battery_soc = 0.76;
  s.twin.battery_voltage_v = 24.1;
  s.physical = s.twin;
  s.physical.position_ned_m += Eigen::Vector3d(1.0, -0.8, 0.3);
  for (int i = 0; i < 40; ++i) s.twin_trail.add({i * 0.3 - 7, 3, -12});
  s.route_ned_m = {{0, 0, -12}, {20, 0, -12}, {20, 20, -12}, {0, 20, -12}};
  s.twin_age_s = 0.01;
  s.physical_age_s = 0.05;
  s.link.valid = true;
  s.link.link_up = true;
  s.link.engagement = "ENGAGED";
  s.link.round_trip_time_s = 0.004;
  s.link.sync_position_error_m = 1.3;
  return s;
}

struct Fixture : ::testing::Test {
  static void SetUpTestSuite() {
    context = std::make_unique<GlContext>(EglPlatform::automatic);
    const auto g = vdt::geometry::Geometry::load_file(std::string(VDT_SOURCE_DIR) + "/config/vehicles/kp2-geometry.yaml");
    vehicle = std::make_unique<VehicleModel>(build_vehicle_model(g));
    world = std::make_unique<WorldModel>(build_world_model(default_world()));
  }
  static void TearDownTestSuite() {
    world.reset();
    vehicle.reset();
    context.reset();
  }
  static inline std::unique_ptr<GlContext> context;
  static inline std::unique_ptr<VehicleModel> vehicle;
  static inline std::unique_ptr<WorldModel> world;
};

std::filesystem::path artefacts() {
  const std::filesystem::path d = std::filesystem::path(VDT_BINARY_DIR) / "render-artefacts";
  std::filesystem::create_directories(d);
  return d;
}

void save(const cv::Mat& rgba, const std::string& name) {
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  cv::imwrite((artefacts() / name).string(), bgr);
}

}  // namespace

TEST_F(Fixture, ContextOnAnExplicitPlatformNamesItsRenderer) {
  const auto& info = context->info();
  EXPECT_TRUE(info.platform == "device" || info.platform == "surfaceless");
  EXPECT_NE(info.renderer, "");
  EXPECT_NE(info.version.find("OpenGL ES 3"), std::string::npos) << info.version;
  std::cout << "EGL platform " << info.platform << ", GL_RENDERER " << info.renderer << "\n";
  if (std::filesystem::exists("/dev/dri") == false) {
    EXPECT_EQ(info.platform, "surfaceless");
    EXPECT_TRUE(info.software);
  }
}

TEST_F(Fixture, SceneShowsSkyGroundAndTheVehicle) {
  SceneRenderer r(*context, *vehicle, *world, 640, 360);
  auto scene = flying_scene();
  cv::Mat img;
  const auto pose = camera_pose(Viewpoint::chase, scene.twin, ViewSettings{});
  r.render(scene, {mono_view(pose, ViewSettings{}, 640, 360)}, img);
  ASSERT_EQ(img.size(), cv::Size(640, 360));
  // Sky at the top row, terrain at the bottom row (the image is top-first).
  const auto sky = img.at<cv::Vec4b>(2, 320), ground = img.at<cv::Vec4b>(357, 320);
  EXPECT_GT(sky[2], sky[0]);       // blue over red
  EXPECT_GT(ground[1], ground[2]);  // green over blue
  // The twin sits at the centre of a chase view: bright airframe pixels around the middle.
  const cv::Mat centre = img(cv::Rect(280, 150, 80, 60));
  cv::Mat gray;
  cv::cvtColor(centre, gray, cv::COLOR_RGBA2GRAY);
  double lo = 0, hi = 0;
  cv::minMaxLoc(gray, &lo, &hi);
  EXPECT_GT(hi, 200);
  // Without the vehicles the centre is different: the model is really drawn.
  auto empty = scene;
  empty.twin.valid = false;
  empty.physical.valid = false;
  cv::Mat img2;
  r.render(empty, {mono_view(pose, ViewSettings{}, 640, 360)}, img2);
  EXPECT_GT(cv::norm(img(cv::Rect(280, 150, 80, 60)), img2(cv::Rect(280, 150, 80, 60)), cv::NORM_L1), 1000.0);
  save(img, "scene_chase_640x360.png");
}

TEST_F(Fixture, EveryViewpointMonoAndStereoWithItsCodeInTheJpeg) {
  auto scene = flying_scene();
  for (bool stereo : {false, true}) {
    PipelineSettings ps;
    ps.stereo = stereo;
    ps.width = 640;
    ps.height = 360;
    ps.eye_width = 480;
    ps.eye_height = 540;
    ps.lens_warp = stereo;
    FramePipeline pipeline(*context, *vehicle, *world, ps);
    for (auto vp : {Viewpoint::chase, Viewpoint::cockpit, Viewpoint::ground, Viewpoint::top}) {
      EncodedFrame f;
      pipeline.render(scene, vp, f);
      ASSERT_GT(f.jpeg.size(), 1000u);
      const cv::Mat back = decode_jpeg_rgba(f.jpeg);
      EXPECT_EQ(back.cols, stereo ? 960 : 640);
      const auto code = read_frame_code(back);
      ASSERT_TRUE(code.has_value()) << to_string(vp);
      EXPECT_EQ(code->sequence, 777u);
      EXPECT_EQ(code->stamp_us, scene.twin.stamp_ns / 1000);
      save(back, std::string(stereo ? "stereo_" : "mono_") + to_string(vp) + ".png");
    }
  }
}

TEST_F(Fixture, StaleTwinIsShownAsStale) {
  PipelineSettings ps;
  ps.width = 640;
  ps.height = 360;
  FramePipeline pipeline(*context, *vehicle, *world, ps);
  auto scene = flying_scene();
  EncodedFrame fresh, stale;
  pipeline.render(scene, Viewpoint::chase, fresh);
  const cv::Mat a = pipeline.last_image().clone();
  scene.twin_age_s = 3.0;
  pipeline.render(scene, Viewpoint::chase, stale);
  const cv::Mat b = pipeline.last_image();
  // The red banner covers the lower middle of the view.
  const cv::Rect banner(220, static_cast<int>(360 * 0.72) + 4, 160, 14);
  const cv::Scalar ma = cv::mean(a(banner)), mb = cv::mean(b(banner));
  EXPECT_GT(mb[0], 150);  // red, with white text on it
  EXPECT_GT(mb[0], mb[1] + 60);
  EXPECT_GT(cv::norm(ma - mb), 50.0);
  save(b, "mono_chase_stale.png");
}

TEST_F(Fixture, OverlappedPipelineGivesTheSequentialFramesInOrder) {
  PipelineSettings ps;
  ps.stereo = true;
  ps.eye_width = 320;
  ps.eye_height = 360;
  FramePipeline sequential(*context, *vehicle, *world, ps);
  FramePipeline two_threads(*context, *vehicle, *world, ps);
  std::vector<std::string> expected, got;
  std::vector<std::uint32_t> sequences;
  auto scene = flying_scene();
  for (int i = 0; i < 6; ++i) {
    scene.twin.sequence = 100 + i;
    scene.twin.position_ned_m.x() += 0.5;
    EncodedFrame f;
    sequential.render(scene, Viewpoint::chase, f);
    expected.push_back(f.jpeg);
  }
  scene = flying_scene();
  {
    OverlappedPipeline overlapped(two_threads, [&](EncodedFrame& f) {
      got.push_back(f.jpeg);
      sequences.push_back(f.code.sequence);
      EXPECT_LE(f.stamps.picked_ns, f.stamps.rendered_ns);
      EXPECT_LE(f.stamps.rendered_ns, f.stamps.encoded_ns);
    });
    for (int i = 0; i < 6; ++i) {
      scene.twin.sequence = 100 + i;
      scene.twin.position_ned_m.x() += 0.5;
      overlapped.submit(scene, Viewpoint::chase);
    }
    overlapped.drain();
    EXPECT_EQ(overlapped.finished(), 6u);
  }
  ASSERT_EQ(got.size(), 6u);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(sequences[i], 100u + i);
    EXPECT_EQ(got[i], expected[i]) << "frame " << i << " differs from the sequential pipeline's";
  }
}

TEST_F(Fixture, SharedStereoHudIsTheSamePictureOnBothEyes) {
  PipelineSettings ps;
  ps.stereo = true;
  ps.eye_width = 320;
  ps.eye_height = 360;
  auto scene = flying_scene();
  scene.twin_age_s = 3.0;  // the STALE banner too
  FramePipeline with_hud(*context, *vehicle, *world, ps);
  PipelineSettings bare = ps;
  bare.hud = false;
  FramePipeline without(*context, *vehicle, *world, bare);
  EncodedFrame f;
  with_hud.render(scene, Viewpoint::chase, f);
  const cv::Mat a = with_hud.last_image().clone();
  without.render(scene, Viewpoint::chase, f);
  const cv::Mat b = without.last_image();
  // Where the HUD drew (the pixels that differ from the bare frame), each eye holds the same colour.
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  cv::Mat drawn;
  cv::cvtColor(diff, drawn, cv::COLOR_RGBA2GRAY);
  const cv::Rect left(0, 40, 320, 320), right(320, 40, 320, 320);  // below the frame code
  int same = 0, total = 0;
  for (int y = 0; y < left.height; ++y)
    for (int x = 0; x < left.width; ++x) {
      if (drawn(left).at<uchar>(y, x) < 40) continue;  // not HUD here
      ++total;
      same += cv::norm(a(left).at<cv::Vec4b>(y, x), a(right).at<cv::Vec4b>(y, x)) < 3 ? 1 : 0;
    }
  EXPECT_GT(total, 2000) << "the HUD drew almost nothing";
  EXPECT_GT(same, total * 95 / 100) << same << " of " << total;
  save(a, "stereo_shared_hud.png");
}
