// Inverse mapping: each CCD pixel samples the thermal frame where the calibration says it lies.
#include "calibration/thermal_registration.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace rgbt::calibration {

ThermalRegistration::ThermalRegistration(const AlignmentModel& model) {
  const Eigen::Matrix2d inverse = model.matrix.leftCols<2>().inverse();
  rgb_to_ir_.leftCols<2>() = inverse;
  rgb_to_ir_.col(2) = -inverse * model.matrix.col(2);
}

template <typename Pixel>
void ThermalRegistration::resample(const cv::Mat& src, cv::Mat& dst) const {
  const int w = src.cols;
  const int h = src.rows;
  const auto& m = rgb_to_ir_;
  for (int y = 0; y < h; ++y) {
    auto* out = dst.ptr<Pixel>(y);
    // Along a row the source position moves by the matrix's first column per pixel.
    double sx = m(0, 1) * y + m(0, 2);
    double sy = m(1, 1) * y + m(1, 2);
    for (int x = 0; x < w; ++x, sx += m(0, 0), sy += m(1, 0)) {
      const double fx0 = std::floor(sx);
      const double fy0 = std::floor(sy);
      const auto x0 = static_cast<int>(fx0);
      const auto y0 = static_cast<int>(fy0);
      if (x0 < 0 || y0 < 0 || x0 >= w || y0 >= h) {
        out[x] = 0;
        continue;
      }
      const int x1 = std::min(x0 + 1, w - 1);
      const int y1 = std::min(y0 + 1, h - 1);
      const double ax = sx - fx0;
      const double ay = sy - fy0;
      const Pixel* r0 = src.ptr<Pixel>(y0);
      const Pixel* r1 = src.ptr<Pixel>(y1);
      const double top = r0[x0] + ax * (r0[x1] - r0[x0]);
      const double bottom = r1[x0] + ax * (r1[x1] - r1[x0]);
      out[x] = static_cast<Pixel>(top + ay * (bottom - top) + 0.5);
    }
  }
}

void ThermalRegistration::apply(const cv::Mat& src, cv::Mat& dst) const {
  if (src.size() != dst.size() || src.type() != dst.type())
    throw std::invalid_argument("thermal registration: the source and destination differ");
  if (src.type() == CV_8UC1) return resample<std::uint8_t>(src, dst);
  if (src.type() == CV_16UC1) return resample<std::uint16_t>(src, dst);
  throw std::invalid_argument("thermal registration: expected 8- or 16-bit grey");
}

}  // namespace rgbt::calibration
