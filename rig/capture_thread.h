// A camera's capture side of the rig loop: grabs frames (on its own thread, or pumped by the
// loop on a virtual clock), converts each into a preallocated slot (BGR for the CCD, 8-bit for
// the thermal camera, its raw 16-bit kept beside, both registered onto the CCD when calibrated)
// and hands slots to the loop through lock-free rings, so neither side waits for the other.
#pragma once

#include <atomic>
#include <opencv2/core.hpp>
#include <optional>
#include <thread>

#include "calibration/thermal_registration.h"
#include "drivers/camera/camera.h"
#include "drivers/camera/frame_conversion.h"
#include "rig/cycle_topic.h"
#include "rt/rt_setup.h"
#include "rt/spsc_ring.h"

namespace rgbt::rig {

enum class CaptureBand { visible, thermal };

class CaptureThread {
 public:
  static constexpr int slots = 8;

  // `camera` is configured already; slots are sized from what it granted.
  CaptureThread(drivers::Camera& camera, CaptureBand band, drivers::ThermalMapping mapping = {});
  ~CaptureThread();
  CaptureThread(const CaptureThread&) = delete;
  CaptureThread& operator=(const CaptureThread&) = delete;

  // Thermal: from now on each frame is warped into the CCD's coordinates with `model` (IR → RGB)
  // and onto its `ccd` frame size, so the tracker and the recorder see registered pairs on one
  // pixel grid. Resizes the slots to the CCD's size; call before streaming.
  void register_onto_ccd(const calibration::AlignmentModel& model, cv::Size ccd);
  // The size of the frames handed over: the camera's own, or the CCD's once registered onto it.
  cv::Size frame_size() const { return frames_[0].image.size(); }

  // Grabs and converts every frame the camera delivers until `deadline_ns`.
  void pump(std::int64_t deadline_ns);
  // The capture thread, with its own RT set-up (a refused part is said on stderr).
  void start_thread(rt::Clock& clock, const rt::RtRequest& rt = {});
  void stop_thread();

  // Loop side: the newest frame handed over since the last call (older ones go back to the
  // free slots), or the one held before when none is newer; nullptr before the first.
  const CapturedFrame* newest();
  bool fresh() const { return fresh_; }  // newest() returned a frame not seen before
  // The frame handed over just before the newest, held too: free-running cameras' frames that
  // match can be one period apart in arrival. nullptr until there are two.
  const CapturedFrame* previous() const {
    return previous_ >= 0 ? &frames_[static_cast<std::size_t>(previous_)] : nullptr;
  }
  // The camera said `lost` last: a recording's end, or a V4L2 device being reopened.
  bool ended() const { return ended_.load(std::memory_order_acquire); }
  std::int64_t last_frame_ns() const { return last_frame_ns_.load(std::memory_order_acquire); }
  std::uint64_t dropped_no_slot() const { return dropped_no_slot_.load(std::memory_order_acquire); }
  // Frames lost before the loop saw them: the camera's drops and those with no free slot.
  std::uint64_t dropped() const {
    return camera_dropped_.load(std::memory_order_acquire) + dropped_no_slot();
  }
  const drivers::Camera& camera() const { return camera_; }

 private:
  void take(const drivers::CameraFrame& frame);
  void take_thermal(const drivers::CameraFrame& frame, CapturedFrame& f);

  drivers::Camera& camera_;
  CaptureBand band_;
  drivers::ThermalConverter thermal_;
  const drivers::sim::SimCamera* simulated_;
  std::optional<calibration::ThermalRegistration> registration_;
  cv::Mat unregistered_;  // the converted frame before the warp
  cv::Mat unregistered16_;
  std::array<CapturedFrame, slots> frames_;
  rt::SpscRing<int, 16> ready_;  // capture → loop
  rt::SpscRing<int, 16> free_;   // loop → capture
  int held_ = -1;                // the slot the loop is reading
  int previous_ = -1;            // the slot handed over before it
  bool fresh_ = false;
  std::atomic<bool> ended_{false};
  std::atomic<std::int64_t> last_frame_ns_{0};
  std::atomic<std::uint64_t> dropped_no_slot_{0};
  std::atomic<std::uint64_t> camera_dropped_{0};
  bool reading_ = false;
  std::uint64_t dropped_before_reading_ = 0;  // the camera's count, readable by any thread
  std::atomic<bool> running_{false};
  std::thread thread_;
};

}  // namespace rgbt::rig
