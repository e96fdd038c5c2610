// Finding the collimator's target (a heated pinhole spot or a reticle cross) in one frame of
// either band to a fraction of a pixel, and averaging a run of frames with outliers rejected.
#pragma once

#include <opencv2/core.hpp>
#include <span>
#include <string>
#include <vector>

namespace rgbt::calibration {

enum class TargetShape { spot, cross };
enum class TargetPolarity { bright, dark };

struct TargetSpec {
  TargetShape shape = TargetShape::spot;
  TargetPolarity polarity = TargetPolarity::bright;
  double min_contrast_sigma = 8.0;      // a target stands this many noise sigmas off the background
  int min_area_px = 4;                  // smaller blobs are noise
  double full_scale = 0.0;              // the sensor's clipping level; 0: the pixel type's maximum
  double max_saturated_fraction = 0.7;  // more of the target's core clipped: refused
};

struct TargetDetection {
  double x = 0.0;  // 0-based pixel coordinates of the target's centre
  double y = 0.0;
  double contrast = 0.0;  // peak over the background, in noise sigmas
  double saturated_fraction = 0.0;
};

// A detection, or the reason there is none; never a position without a target behind it.
struct DetectionResult {
  bool found = false;
  TargetDetection target;
  std::string reason;
};

// `image`: 8-bit grey or BGR, or 16-bit grey (raw thermal counts).
DetectionResult detect_target(const cv::Mat& image, const TargetSpec& spec);

// One target position from a run of frames: the mean of the detections that agree.
struct AveragedTarget {
  double x = 0.0;
  double y = 0.0;
  double spread_px = 0.0;  // RMS distance of the kept detections from their mean
  int frames_used = 0;
  int frames_rejected = 0;
};

// Detections further than `reject_px` (or 3 robust sigmas, whichever is larger) from the median
// are outliers: a frame torn, a flicker. Throws std::invalid_argument when none is given.
AveragedTarget average_detections(std::span<const TargetDetection> detections,
                                  double reject_px = 0.25);

}  // namespace rgbt::calibration
