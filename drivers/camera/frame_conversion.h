// Turns camera frames into the tracker's working images, in buffers allocated before streaming.
#pragma once

#include <array>
#include <opencv2/core.hpp>

#include "drivers/camera/camera.h"

namespace rgbt::drivers {

// OpenCV spreads a large conversion over its own thread pool, which allocates as it grows and
// competes with the rig's pinned capture and loop threads. The rig converts on the calling
// thread: call this once at start-up, before streaming.
void convert_on_calling_thread();

// YUYV, UYVY, RGB24, BGR24 and GREY into 8-bit BGR, and MJPEG through OpenCV's decoder. `bgr`
// must already be height × width CV_8UC3; only MJPEG allocates (inside cv::imdecode).
// Throws std::runtime_error for a frame that cannot be decoded or does not fit.
void to_bgr(const CameraFrame& frame, cv::Mat& bgr);

// How 16-bit thermal counts become 8-bit grey.
struct ThermalMapping {
  enum class Mode { fixed, automatic };
  Mode mode = Mode::automatic;
  int low = 0;  // fixed: counts mapped to 0 and 255
  int high = 65535;
  double low_percentile = 0.01;  // automatic: the range between these percentiles…
  double high_percentile = 0.99;
  double smoothing = 0.1;  // …followed with this weight per frame, so the picture does not flicker
};

// Y16 (or GREY, copied) into `grey`, which must already be height × width CV_8UC1.
class ThermalConverter {
 public:
  explicit ThermalConverter(ThermalMapping mapping = {});
  void convert(const CameraFrame& frame, cv::Mat& grey);
  double low() const { return low_; }
  double high() const { return high_; }

 private:
  static constexpr int histogram_bins = 4096;  // 16 counts per bin
  static constexpr int sample_step = 4;
  void follow_range(const CameraFrame& frame);

  ThermalMapping mapping_;
  std::array<std::uint32_t, histogram_bins> histogram_{};
  bool started_ = false;
  double low_ = 0.0;
  double high_ = 65535.0;
};

}  // namespace rgbt::drivers
