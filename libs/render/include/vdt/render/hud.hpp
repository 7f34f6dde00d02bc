// The head-up display drawn with OpenCV over each eye's part of the frame (RGBA): attitude ladder, airspeed and
// altitude tapes, heading, mode and VTOL phase, engagement, link quality and latency, twin-to-aircraft sync
// error, battery, and a STALE banner when the twin or the link is stale.
#pragma once

#include <opencv2/core.hpp>

#include "vdt/render/camera.hpp"
#include "vdt/render/scene_state.hpp"

namespace vdt::render {

struct HudLayout {
  double scale = 1.0;  // text and line sizes relative to a 720-pixel-high eye
};

void draw_hud(cv::Mat& rgba, const cv::Rect& area, const SceneState& scene, Viewpoint viewpoint);

}  // namespace vdt::render
