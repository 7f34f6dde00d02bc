#include "vdt/render/overlapped_pipeline.hpp"

#include <chrono>

namespace vdt::render {

OverlappedPipeline::OverlappedPipeline(FramePipeline& pipeline, Sink sink)
    : pipeline_(pipeline), sink_(std::move(sink)), thread_([this](std::stop_token st) { run(st); }) {}

OverlappedPipeline::~OverlappedPipeline() {
  drain();
  thread_.request_stop();
  changed_.notify_all();
}

void OverlappedPipeline::submit(const SceneState& scene, Viewpoint viewpoint, const std::optional<HeadPose>& head) {
  // The other buffer may still be in the finishing thread's hands; this one is free (handed over at most once
  // before the previous submit returned, and finished before that submit could hand over its own).
  RenderedFrame& frame = buffers_[next_buffer_];
  pipeline_.render_gl(scene, viewpoint, frame, head);
  const auto t0 = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return handed_ == nullptr && !busy_; });
  waited_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  handed_ = &frame;
  next_buffer_ ^= 1;
  changed_.notify_all();
}

void OverlappedPipeline::drain() {
  std::unique_lock lock(mutex_);
  changed_.wait(lock, [&] { return handed_ == nullptr && !busy_; });
}

std::uint64_t OverlappedPipeline::finished() const {
  std::lock_guard lock(mutex_);
  return finished_;
}

double OverlappedPipeline::waited_ms() const {
  std::lock_guard lock(mutex_);
  return waited_ms_;
}

void OverlappedPipeline::run(std::stop_token stop) {
  std::unique_lock lock(mutex_);
  while (true) {
    changed_.wait(lock, stop, [&] { return handed_ != nullptr; });
    if (!handed_) return;  // asked to stop with nothing in hand
    RenderedFrame* frame = handed_;
    handed_ = nullptr;
    busy_ = true;
    lock.unlock();
    pipeline_.finish(*frame, encoded_);
    sink_(encoded_);
    lock.lock();
    busy_ = false;
    ++finished_;
    changed_.notify_all();
  }
}

}  // namespace vdt::render
