// Drawing and encoding the live view's three pictures, off the loop.
#include "operator/console/view_encoder.h"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tracker/track_state.h"

namespace rgbt::op {

using rig::CycleRecord;

namespace {

const cv::Scalar track_colour{80, 220, 60};
const cv::Scalar truth_colour{0, 220, 255};
const cv::Scalar warning_colour{40, 40, 255};

cv::Rect on_view(const Box& b, double scale) {
  return {static_cast<int>((b.x - 1.0) * scale), static_cast<int>((b.y - 1.0) * scale),
          static_cast<int>(b.w * scale), static_cast<int>(b.h * scale)};
}

void label(cv::Mat& picture, const std::string& text, int row, const cv::Scalar& colour) {
  const cv::Point at{6, 18 + 18 * row};
  cv::putText(picture, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 3, cv::LINE_AA);
  cv::putText(picture, text, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1, cv::LINE_AA);
}

// The box, the confidence, the weights, the true box and why the table is held, on one picture.
void draw_overlay(cv::Mat& picture, const ViewFrame& frame, double scale) {
  const CycleRecord& r = frame.record;
  if (r.truth_visible) cv::rectangle(picture, on_view(r.truth, scale), truth_colour, 1);
  char text[128];
  if (r.tracked) {
    // A box the tracker does not trust is drawn thin and in the warning colour, named by its state.
    const bool trusted = r.state == TrackState::tracking;
    const cv::Scalar& colour = trusted ? track_colour : warning_colour;
    cv::rectangle(picture, on_view(r.box, scale), colour, trusted ? 2 : 1);
    std::snprintf(text, sizeof text, "%s%sconf %.2f  weights V %.2f T %.2f",
                  trusted ? "" : track_state_name(r.state), trusted ? "" : "  ", r.confidence,
                  r.visible_weight, r.infrared_weight);
    label(picture, text, 0, colour);
  } else {
    label(picture, r.idle ? "no target: drag a box" : "waiting", 0, {255, 255, 255});
  }
  if (*r.safety != '\0') label(picture, std::string("HELD: ") + r.safety, 1, warning_colour);
}

Jpeg jpeg_of(const cv::Mat& picture) {
  auto bytes = std::make_shared<std::vector<unsigned char>>();
  cv::imencode(".jpg", picture, *bytes, {cv::IMWRITE_JPEG_QUALITY, 80});
  return bytes;
}

}  // namespace

ViewEncoder::ViewEncoder(ViewFrames& frames, const ConsoleSettings& settings, int width, int height)
    : frames_(frames),
      scale_(std::min(1.0, settings.view_width / static_cast<double>(width))),
      tick_(static_cast<std::int64_t>(1e9 / settings.view_fps / 2)),
      view_size_(static_cast<int>(width * scale_), static_cast<int>(height * scale_)) {
  cv::Mat none = cv::Mat::zeros(view_size_, CV_8UC3);
  label(none, "no picture yet", 0, {255, 255, 255});
  const Jpeg blank = jpeg_of(none);
  publish({blank, blank, blank});
  thread_ = std::thread([this, settings] {
    // 19, the least share: at 10 the loop's wake-up still waited up to a scheduler tick behind this
    // thread, and under SCHED_IDLE a busy browser on the same machine starved it (docs/figures.md).
    operator_thread_setup(settings, "view", 19);
    run();
  });
}

ViewEncoder::~ViewEncoder() {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    done_ = true;
  }
  published_.notify_all();
  thread_.join();
}

Jpeg ViewEncoder::next(ViewBand band, std::uint64_t& after, std::chrono::milliseconds timeout) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!published_.wait_for(lock, timeout, [&] { return done_ || number_ > after; }) || done_)
    return nullptr;
  after = number_;
  return jpegs_[static_cast<std::size_t>(band)];
}

void ViewEncoder::publish(std::array<Jpeg, 3> jpegs) {
  {
    const std::lock_guard<std::mutex> lock(mutex_);
    jpegs_ = std::move(jpegs);
    ++number_;
  }
  published_.notify_all();
}

void ViewEncoder::encode(const ViewFrame& frame) {
  cv::Mat visible;
  cv::resize(frame.visible, visible, view_size_, 0, 0, cv::INTER_AREA);
  cv::Mat grey;
  cv::resize(frame.infrared, grey, view_size_, 0, 0, cv::INTER_AREA);
  cv::Mat infrared;
  cv::cvtColor(grey, infrared, cv::COLOR_GRAY2BGR);
  cv::Mat blend = heat_blend(visible, grey);
  for (cv::Mat* picture : {&visible, &infrared, &blend}) draw_overlay(*picture, frame, scale_);
  publish({jpeg_of(visible), jpeg_of(infrared), jpeg_of(blend)});
}

void ViewEncoder::run() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!published_.wait_for(lock, tick_, [this] { return done_; })) {
    lock.unlock();
    if (const ViewFrame* frame = frames_.take()) encode(*frame);
    lock.lock();
  }
}

}  // namespace rgbt::op
