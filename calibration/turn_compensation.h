// Moving a thermal frame to where the table pointed when the CCD frame was exposed: a pan by Δθ
// moves the scene across the CCD's grid by about focal · tan Δθ, exactly so column by column.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace rgbt::calibration {

// How far, in CCD pixels to the right, the scene at the frame's centre moves when the table
// turns from `from_deg` to `to_deg` behind a lens of `focal_px`.
double turn_shift_px(double focal_px, double from_deg, double to_deg);

// A pan between two exposures undone on frames on the CCD's grid (`width` columns, `focal_px`,
// the optical axis through the frame's centre). A column x of the later exposure looks along
// bearing atan((x − c) / f) from the table's later angle; the earlier frame saw that bearing at
// column c + f · tan(atan((x − c) / f) + Δθ). Rows are left as they are: a pan moves the
// scene's rows by under a pixel over the field the rig tracks in.
class PanCompensation {
 public:
  PanCompensation(int width, double focal_px);  // the column map's storage, sized once

  // Sets the map for a turn from `from_deg` (the earlier exposure) to `to_deg`: one tangent per
  // column, whatever the turn.
  void turn(double from_deg, double to_deg);
  // dst = src as seen from the later angle, linearly interpolated between columns; what the
  // earlier frame did not see is 0, as the registration leaves it. `src` and `dst`: one size and
  // type (CV_8UC1 or CV_16UC1), `width` columns, `dst` allocated. Every pixel is written once.
  void move(const cv::Mat& src, cv::Mat& dst) const;

 private:
  template <typename Pixel>
  void move_rows(const cv::Mat& src, cv::Mat& dst) const;

  int width_;
  double focal_px_;
  std::vector<std::int32_t> column_;  // per column: the earlier frame's column on its left…
  std::vector<std::int32_t> weight_;  // …and its right neighbour's weight, in 1/256; -1: unseen
  // Every column maps onto itself (a turn under 1/512 px, as between exposures taken together):
  // the move is a copy, the same bytes for a hundredth of the cost (calibration_bench.cpp).
  bool unmoved_ = false;
};

}  // namespace rgbt::calibration
