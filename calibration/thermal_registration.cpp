// Inverse mapping: each CCD pixel samples the thermal frame where the calibration says it lies.
#include "calibration/thermal_registration.h"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace rgbt::calibration {
namespace {

constexpr int one = 256;  // the weights' fixed point

}  // namespace

ThermalRegistration::ThermalRegistration(const AlignmentModel& model, cv::Size thermal,
                                         cv::Size ccd)
    : thermal_(thermal), ccd_(ccd), taps_(static_cast<std::size_t>(ccd.area())) {
  if (thermal.width < 2 || thermal.height < 2 || ccd.width < 1 || ccd.height < 1)
    throw std::invalid_argument("thermal registration: frame too small");
  const Eigen::Matrix3d inverse = model.homography().inverse();  // CCD → thermal
  for (int y = 0; y < ccd.height; ++y)
    for (int x = 0; x < ccd.width; ++x) {
      const Eigen::Vector3d h = inverse * Eigen::Vector3d(x, y, 1.0);
      Tap& tap = taps_[static_cast<std::size_t>(y) * ccd.width + x];
      if (h.z() <= 0.0) continue;  // behind the thermal camera's horizon
      const Eigen::Vector2d s = h.head<2>() / h.z();
      if (!(s.x() >= 0.0 && s.y() >= 0.0 && s.x() < thermal.width && s.y() < thermal.height))
        continue;
      auto x0 = static_cast<int>(std::floor(s.x()));
      auto y0 = static_cast<int>(std::floor(s.y()));
      auto ax = static_cast<int>(std::lround((s.x() - x0) * one));
      auto ay = static_cast<int>(std::lround((s.y() - y0) * one));
      // On the last column or row, the same sample taken from the neighbour before it, so the
      // 2 × 2 neighbourhood stays inside the frame.
      if (x0 == thermal.width - 1) {
        x0 -= 1;
        ax = one;
      }
      if (y0 == thermal.height - 1) {
        y0 -= 1;
        ay = one;
      }
      tap.offset = y0 * thermal.width + x0;
      tap.ax = static_cast<std::uint16_t>(ax);
      tap.ay = static_cast<std::uint16_t>(ay);
    }
}

template <typename Pixel, typename Wide>
void ThermalRegistration::resample(const cv::Mat& src, cv::Mat& dst) const {
  const auto* in = src.ptr<Pixel>();
  auto* out = dst.ptr<Pixel>();
  const std::size_t n = taps_.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Tap t = taps_[i];
    if (t.offset < 0) {
      out[i] = 0;
      continue;
    }
    const Pixel* p = in + t.offset;
    const Wide top = Wide{p[0]} * (one - t.ax) + Wide{p[1]} * t.ax;
    const Wide bottom = Wide{p[thermal_.width]} * (one - t.ax) + Wide{p[thermal_.width + 1]} * t.ax;
    out[i] = static_cast<Pixel>((top * (one - t.ay) + bottom * t.ay + one * one / 2) / (one * one));
  }
}

void ThermalRegistration::apply(const cv::Mat& src, cv::Mat& dst) const {
  if (src.size() != thermal_ || dst.size() != ccd_ || src.type() != dst.type() ||
      !src.isContinuous() || !dst.isContinuous())
    throw std::invalid_argument("thermal registration: frames of another size, type or layout");
  if (src.type() == CV_8UC1) return resample<std::uint8_t, std::uint32_t>(src, dst);
  if (src.type() == CV_16UC1) return resample<std::uint16_t, std::uint64_t>(src, dst);
  throw std::invalid_argument("thermal registration: expected 8- or 16-bit grey");
}

}  // namespace rgbt::calibration
