// The frame pipeline on two threads: the caller's (GL) thread draws and reads back frame k+1 while a finishing
// thread draws the HUD on frame k, warps and encodes it, and hands it to the sink. At most one frame is in each
// stage (two frame buffers in all): submit() waits for the finishing thread rather than queueing, so a frame is
// never older than two frame times and nothing piles up when the machine is slow.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include "vdt/render/frame_pipeline.hpp"

namespace vdt::render {

class OverlappedPipeline {
 public:
  // Called on the finishing thread with each finished frame, in order.
  using Sink = std::function<void(EncodedFrame&)>;
  // The pipeline must outlive this object; its render_gl is used from the submitting thread, finish from ours.
  OverlappedPipeline(FramePipeline& pipeline, Sink sink);
  ~OverlappedPipeline();  // finishes the frame in hand, then stops the thread
  OverlappedPipeline(const OverlappedPipeline&) = delete;
  OverlappedPipeline& operator=(const OverlappedPipeline&) = delete;

  // On the GL thread: renders the frame, waits until the finishing thread is free, hands the frame over.
  void submit(const SceneState& scene, Viewpoint viewpoint, const std::optional<HeadPose>& head = std::nullopt);
  // Waits until every submitted frame went to the sink.
  void drain();
  std::uint64_t finished() const;
  // Time the GL thread waited for the finishing thread, summed (a sign that finishing is the slower stage).
  double waited_ms() const;

 private:
  void run(std::stop_token stop);

  FramePipeline& pipeline_;
  Sink sink_;
  RenderedFrame buffers_[2];
  int next_buffer_ = 0;
  mutable std::mutex mutex_;
  std::condition_variable_any changed_;
  RenderedFrame* handed_ = nullptr;  // waiting for the finishing thread
  bool busy_ = false;                // the finishing thread holds a frame
  std::uint64_t finished_ = 0;
  double waited_ms_ = 0;
  EncodedFrame encoded_;
  std::jthread thread_;  // last: started once everything above exists
};

}  // namespace vdt::render
