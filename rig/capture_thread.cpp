// Grabbing, converting and handing over frames in preallocated slots.
#include "rig/capture_thread.h"

#include <cstdio>
#include <cstring>

namespace rgbt::rig {

CaptureThread::CaptureThread(drivers::Camera& camera, CaptureBand band,
                             drivers::ThermalMapping mapping)
    : camera_(camera),
      band_(band),
      thermal_(mapping),
      simulated_(dynamic_cast<const drivers::sim::SimCamera*>(&camera)) {
  const drivers::CameraConfig& g = camera.granted();
  for (int k = 0; k < slots; ++k) {
    CapturedFrame& f = frames_[static_cast<std::size_t>(k)];
    f.image.create(g.height, g.width, band == CaptureBand::visible ? CV_8UC3 : CV_8UC1);
    if (band == CaptureBand::thermal && g.format == drivers::PixelFormat::y16)
      f.raw16.create(g.height, g.width, CV_16UC1);
    free_.push(k);
  }
}

CaptureThread::~CaptureThread() { stop_thread(); }

void CaptureThread::register_onto_ccd(const calibration::AlignmentModel& model, cv::Size ccd) {
  const drivers::CameraConfig& g = camera_.granted();
  registration_.emplace(model, cv::Size(g.width, g.height), ccd);
  unregistered_.create(g.height, g.width, CV_8UC1);
  const bool counts = g.format == drivers::PixelFormat::y16;
  if (counts) unregistered16_.create(g.height, g.width, CV_16UC1);
  for (CapturedFrame& f : frames_) {
    f.image.create(ccd, CV_8UC1);
    if (counts) f.raw16.create(ccd, CV_16UC1);
  }
}

// Converted (and registered) into the slot; what the thermal camera did not see is zero.
void CaptureThread::take_thermal(const drivers::CameraFrame& frame, CapturedFrame& f) {
  cv::Mat& grey = registration_ ? unregistered_ : f.image;
  thermal_.convert(frame, grey);
  if (registration_) registration_->apply(grey, f.image);
  if (f.raw16.empty()) return;
  cv::Mat& raw = registration_ ? unregistered16_ : f.raw16;
  for (int row = 0; row < frame.height; ++row)
    std::memcpy(raw.ptr(row), frame.data + static_cast<std::size_t>(row) * frame.stride,
                static_cast<std::size_t>(frame.width) * 2);
  if (registration_) registration_->apply(raw, f.raw16);
}

void CaptureThread::take(const drivers::CameraFrame& frame) {
  int slot = -1;
  if (!free_.pop(slot)) {  // the loop holds every slot: this frame is lost, loudly counted
    dropped_no_slot_.fetch_add(1, std::memory_order_acq_rel);
    return;
  }
  CapturedFrame& f = frames_[static_cast<std::size_t>(slot)];
  if (band_ == CaptureBand::visible) {
    drivers::to_bgr(frame, f.image);
  } else {
    take_thermal(frame, f);
  }
  f.timestamp_ns = frame.timestamp_ns;
  f.sequence = frame.sequence;
  f.flags = frame.flags;
  if (simulated_ != nullptr) f.truth = simulated_->last_truth();
  last_frame_ns_.store(frame.timestamp_ns, std::memory_order_release);
  ended_.store(false, std::memory_order_release);
  ready_.push(slot);  // never full: there are as many ring places as slots
}

void CaptureThread::pump(std::int64_t deadline_ns) {
  drivers::CameraFrame frame;
  while (true) {
    const drivers::NextStatus status = camera_.next(deadline_ns, frame);
    // What the camera lost before the first frame read here (while the table homed) is not a
    // drop of the loop's.
    if (status == drivers::NextStatus::frame && !reading_) {
      reading_ = true;
      dropped_before_reading_ = camera_.counters().dropped;
    }
    camera_dropped_.store(camera_.counters().dropped - dropped_before_reading_,
                          std::memory_order_release);
    if (status == drivers::NextStatus::lost) {
      ended_.store(true, std::memory_order_release);
      return;
    }
    if (status == drivers::NextStatus::timeout) return;
    take(frame);
    camera_.release(frame);
  }
}

void CaptureThread::start_thread(rt::Clock& clock, const rt::RtRequest& rt) {
  running_.store(true, std::memory_order_release);
  thread_ = std::thread([this, &clock, rt] {
    for (const std::string& warning : rt::apply_rt(rt))
      std::fprintf(stderr, "warning: capture thread: %s\n", warning.c_str());
    while (running_.load(std::memory_order_acquire)) {
      pump(clock.now_ns() + 100'000'000);
      if (ended()) clock.sleep_until_ns(clock.now_ns() + 10'000'000);  // a V4L2 reopen's back-off
    }
  });
}

void CaptureThread::stop_thread() {
  running_.store(false, std::memory_order_release);
  if (thread_.joinable()) thread_.join();
}

const CapturedFrame* CaptureThread::newest() {
  int slot = -1;
  int newest = -1;
  int before = -1;
  while (ready_.pop(slot)) {
    if (before >= 0) free_.push(before);
    before = newest;
    newest = slot;
  }
  fresh_ = newest >= 0;
  if (fresh_) {
    if (before < 0) {
      before = held_;  // one new frame: the one held so far comes just before it
    } else if (held_ >= 0) {
      free_.push(held_);
    }
    if (previous_ >= 0) free_.push(previous_);
    previous_ = before;
    held_ = newest;
  }
  return held_ >= 0 ? &frames_[static_cast<std::size_t>(held_)] : nullptr;
}

}  // namespace rgbt::rig
