// Target boxes as the benchmarks write them: 1-based top-left corner, width and height in pixels.
#pragma once

#include <algorithm>
#include <cmath>

namespace rgbt {

struct Box {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;

  bool operator==(const Box&) const = default;
};

inline bool is_finite(const Box& box) {
  return std::isfinite(box.x) && std::isfinite(box.y) && std::isfinite(box.w) &&
         std::isfinite(box.h);
}

// A box a tracker can be initialised with or scored against: finite and not empty.
inline bool is_valid(const Box& box) { return is_finite(box) && box.w > 0.0 && box.h > 0.0; }

// The box ground truth holds where the target is out of view: it matches nothing.
inline Box absent_target() {
  const double nan = std::nan("");
  return Box{nan, nan, nan, nan};
}

inline double centre_x(const Box& box) { return box.x + box.w / 2.0; }
inline double centre_y(const Box& box) { return box.y + box.h / 2.0; }

// Intersection over union with inclusive pixel coordinates (right = x + w - 1), as the
// toolkits compute it; NaN when either box is not finite.
inline double overlap(const Box& a, const Box& b) {
  if (!is_finite(a) || !is_finite(b)) return std::nan("");
  const double left = std::max(a.x, b.x);
  const double top = std::max(a.y, b.y);
  const double right = std::min(a.x + a.w - 1.0, b.x + b.w - 1.0);
  const double bottom = std::min(a.y + a.h - 1.0, b.y + b.h - 1.0);
  const double intersection = std::max(0.0, right - left + 1.0) * std::max(0.0, bottom - top + 1.0);
  const double united = a.w * a.h + b.w * b.h - intersection;
  return intersection / united;
}

// Intersection over union of the boxes' areas, as continuous rectangles (the annotation's and
// the tests' measure of agreement, which no toolkit figure depends on).
inline double area_overlap(const Box& a, const Box& b) {
  const double w = std::max(0.0, std::min(a.x + a.w, b.x + b.w) - std::max(a.x, b.x));
  const double h = std::max(0.0, std::min(a.y + a.h, b.y + b.h) - std::max(a.y, b.y));
  const double both = w * h;
  return both / (a.w * a.h + b.w * b.h - both);
}

}  // namespace rgbt
