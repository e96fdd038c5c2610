// Rendering the simulated cameras' frames from the scene at the table's angle.
#include "drivers/sim/sim_camera.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <numbers>
#include <random>
#include <stdexcept>

namespace rgbt::drivers::sim {
namespace {

constexpr double degrees = 180.0 / std::numbers::pi;
constexpr std::size_t noise_texture = 1 << 16;

}  // namespace

SimCamera::SimCamera(Simulator& rig, const SimCameraConfig& config) : rig_(rig), c_(config) {}

void SimCamera::configure(const CameraConfig& config) {
  const int height = c_.height > 0 ? c_.height : rig_.scene().config().height;
  if (config.width < 16 || config.fps <= 0)
    throw std::invalid_argument("sim camera: width must be at least 16 and fps positive");
  granted_ = config;
  granted_.height = height;
  granted_.format = c_.band == Band::visible ? PixelFormat::bgr24 : PixelFormat::y16;
  granted_.buffers = slots;
  const int w = granted_.width;
  focal_px_ = focal_length_px(w, c_.hfov_deg);
  frame_bytes_ = static_cast<std::size_t>(w) * height * bytes_per_pixel(granted_.format);
  pixels_.assign(frame_bytes_ * slots, 0);
  columns_.assign(static_cast<std::size_t>(w), 0);
  bearings_.assign(static_cast<std::size_t>(w), 0.0);
  const std::size_t channels = c_.band == Band::visible ? 3 : 1;
  canvas_.assign(static_cast<std::size_t>(w) * height * channels, 0.0f);
  row_.assign(static_cast<std::size_t>(w) * channels, 0.0f);
  std::mt19937_64 generator(c_.seed);
  std::normal_distribution<float> gauss(0.0f, 1.0f);
  noise_.resize(noise_texture);
  for (float& n : noise_) n = gauss(generator);
  truth_.clear();
  truth_.reserve(c_.truth_capacity);
}

void SimCamera::start() {
  streaming_ = true;
  sequence_ = 0;
  start_ns_ = rig_.clock().now_ns();
  random_.reseed(c_.seed);
}

// Where each image column looks, from the table's angle and the camera's offset.
void SimCamera::aim(double angle_deg) {
  const int w = granted_.width;
  const double shift = c_.band == Band::thermal ? c_.misalign_x_px : 0.0;
  for (int x = 0; x < w; ++x) {
    const double bearing = angle_deg + std::atan((x + 0.5 - w / 2.0 - shift) / focal_px_) * degrees;
    bearings_[static_cast<std::size_t>(x)] = bearing;
    columns_[static_cast<std::size_t>(x)] = rig_.scene().column_of(bearing);
  }
}

int SimCamera::row_shift() const {
  return c_.band == Band::thermal ? static_cast<int>(std::lround(c_.misalign_y_px)) : 0;
}

double SimCamera::scene_row(double y) const {
  const double ratio = c_.scene_focal_px > 0.0 ? c_.scene_focal_px / focal_px_ : 1.0;
  const int scene_h = rig_.scene().config().height;
  return scene_h / 2.0 - 0.5 + ratio * (y + 0.5 - granted_.height / 2.0) - row_shift();
}

double SimCamera::own_row(double scene_y) const {
  const double ratio = c_.scene_focal_px > 0.0 ? c_.scene_focal_px / focal_px_ : 1.0;
  const int scene_h = rig_.scene().config().height;
  return (scene_y + row_shift() + 0.5 - scene_h / 2.0) / ratio + granted_.height / 2.0 - 0.5;
}

std::pair<int, int> SimCamera::target_rows(const SimTarget& target) const {
  const int scene_h = rig_.scene().config().height;
  const auto row = [&](double fraction) {
    return static_cast<int>(std::lround(own_row(static_cast<int>(fraction * scene_h))));
  };
  return {row(target.top), row(target.bottom)};
}

void SimCamera::draw_background() {
  const Scene& scene = rig_.scene();
  const int w = granted_.width;
  const int h = granted_.height;
  const int scene_h = scene.config().height;
  for (int y = 0; y < h; ++y) {
    const int source = std::clamp(static_cast<int>(std::lround(scene_row(y))), 0, scene_h - 1);
    float* out = canvas_.data() + static_cast<std::size_t>(y) * w * channels();
    if (c_.band == Band::visible) {
      const auto* in = scene.visible().ptr<cv::Vec3b>(source);
      for (int x = 0; x < w; ++x) {
        const cv::Vec3b& p = in[columns_[static_cast<std::size_t>(x)]];
        for (int ch = 0; ch < 3; ++ch) out[3 * x + ch] = p[ch];
      }
    } else {
      const auto* in = scene.temperature().ptr<float>(source);
      for (int x = 0; x < w; ++x) out[x] = in[columns_[static_cast<std::size_t>(x)]];
    }
  }
}

// Targets over the background, then the occluders over both.
void SimCamera::draw_targets(double t_s) {
  const Scene& scene = rig_.scene();
  const SceneConfig& sc = scene.config();
  const int w = granted_.width;
  const int h = granted_.height;
  for (std::size_t k = 0; k < sc.targets.size(); ++k) {
    const SimTarget& target = sc.targets[k];
    const double centre = target.bearing_at(t_s);
    const auto [top, bottom] = target_rows(target);
    // One temperature all over: the ground's at its foot, plus its warmth outside a crossover.
    const int foot = std::clamp(static_cast<int>(target.bottom * sc.height), 0, sc.height - 1);
    const float kelvin = scene.temperature().at<float>(foot, scene.column_of(centre)) +
                         (target.crossing_over(t_s) ? 0.0f : static_cast<float>(target.warmth_k));
    for (int x = 0; x < w; ++x) {
      const double d = bearing_difference(bearings_[static_cast<std::size_t>(x)], centre);
      if (std::abs(d) > target.width_deg / 2.0) continue;
      const double u = d / target.width_deg + 0.5;
      for (int y = std::max(0, top); y < std::min(h, bottom); ++y) {
        float* p = canvas_.data() + (static_cast<std::size_t>(y) * w + x) * channels();
        if (c_.band == Band::thermal) {
          p[0] = kelvin;
          continue;
        }
        const cv::Vec3b colour =
            scene.target_colour(k, u, static_cast<double>(y - top) / (bottom - top));
        for (int ch = 0; ch < 3; ++ch) p[ch] = colour[ch];
      }
    }
  }
  for (const SimOccluder& occluder : sc.occluders) {
    for (int x = 0; x < w; ++x) {
      if (std::abs(bearing_difference(bearings_[static_cast<std::size_t>(x)],
                                      occluder.bearing_deg)) > occluder.width_deg / 2.0)
        continue;
      for (int y = h / 6; y < h; ++y) {
        float* p = canvas_.data() + (static_cast<std::size_t>(y) * w + x) * channels();
        for (std::size_t ch = 0; ch < channels(); ++ch)
          p[ch] = c_.band == Band::thermal ? 278.0f : static_cast<float>(60 + (y / 4) % 2 * 20);
      }
    }
  }
}

// The collimator's uniform field and its target, a Gaussian spot where the target's bearing falls
// in this camera (the thermal camera's misalignment included).
void SimCamera::draw_collimator(double pointing_deg) {
  const SimCollimator& c = rig_.scene().config().collimator;
  const int w = granted_.width;
  const int h = granted_.height;
  const double shift = c_.band == Band::thermal ? c_.misalign_x_px : 0.0;
  const double d = bearing_difference(c.bearing_deg, pointing_deg);
  const double x0 = w / 2.0 + shift - 0.5 + focal_px_ * std::tan(d / degrees);
  const double y0 = own_row(c.row * rig_.scene().config().height);
  const bool thermal = c_.band == Band::thermal;
  const double field = thermal ? c.field_k : c.field_grey;
  const double peak = thermal ? c.warmth_k : c.contrast_grey;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double r2 = (x - x0) * (x - x0) + (y - y0) * (y - y0);
      const auto v = static_cast<float>(
          field + peak * std::exp(-0.5 * r2 / (c.spot_sigma_px * c.spot_sigma_px)));
      float* p = canvas_.data() + (static_cast<std::size_t>(y) * w + x) * channels();
      for (std::size_t ch = 0; ch < channels(); ++ch) p[ch] = v;
    }
}

// The table's travel during the exposure smears each row: a box filter that wide.
void SimCamera::blur(double travel_deg) {
  const int width_px = static_cast<int>(std::lround(std::abs(travel_deg) * focal_px_ / degrees));
  if (width_px < 2) return;
  const int w = granted_.width;
  const auto ch = static_cast<int>(channels());
  for (int y = 0; y < granted_.height; ++y) {
    float* line = canvas_.data() + static_cast<std::size_t>(y) * w * ch;
    std::copy(line, line + w * ch, row_.begin());
    for (int x = 0; x < w; ++x) {
      const int from = std::max(0, x - width_px / 2);
      const int to = std::min(w, from + width_px);
      for (int c = 0; c < ch; ++c) {
        float sum = 0.0f;
        for (int i = from; i < to; ++i) sum += row_[static_cast<std::size_t>(i * ch + c)];
        line[x * ch + c] = sum / static_cast<float>(to - from);
      }
    }
  }
}

void SimCamera::render(std::int64_t exposure_ns, double pointing_deg, std::uint8_t* out) {
  aim(pointing_deg);
  if (rig_.collimator_shown()) {
    draw_collimator(pointing_deg);
  } else {
    draw_background();
    draw_targets(rig_.seconds_at(exposure_ns));
  }
  // The turn during this frame's exposure, which a late render must not take from the table now.
  blur(rig_.table_travel_deg(exposure_ns - static_cast<std::int64_t>(c_.exposure_s * 1e9),
                             exposure_ns));
  const std::size_t offset = static_cast<std::size_t>(random_.uniform() * noise_texture);
  const auto sigma = static_cast<float>(c_.noise);
  const std::size_t n = canvas_.size();
  if (c_.band == Band::visible) {
    for (std::size_t i = 0; i < n; ++i) {
      const float v = canvas_[i] + sigma * noise_[(offset + i * 7919) % noise_texture];
      out[i] = static_cast<std::uint8_t>(std::clamp(v + 0.5f, 0.0f, 255.0f));
    }
    return;
  }
  const auto gain = static_cast<float>(c_.counts_per_kelvin);
  const auto base = static_cast<float>(c_.counts_offset);
  for (std::size_t i = 0; i < n; ++i) {
    const float kelvin = canvas_[i] + sigma * noise_[(offset + i * 7919) % noise_texture];
    const auto counts = static_cast<std::uint16_t>(
        std::clamp(base + gain * (kelvin - 250.0f) + 0.5f, 0.0f, 65535.0f));
    std::memcpy(out + 2 * i, &counts, 2);
  }
}

TruthBox SimCamera::truth_at(double t_s, double pointing_deg) const {
  const SceneConfig& sc = rig_.scene().config();
  if (sc.targets.empty()) return {};
  const SimTarget& target = sc.targets.front();
  const double centre = bearing_difference(target.bearing_at(t_s), pointing_deg);
  const double left = centre - target.width_deg / 2.0;
  const double right = centre + target.width_deg / 2.0;
  if (left <= -89.0 || right >= 89.0) return {};
  // Behind an occluder from edge to edge, the target is out of view.
  for (const SimOccluder& occluder : sc.occluders) {
    const double middle = bearing_difference(occluder.bearing_deg, pointing_deg);
    if (left >= middle - occluder.width_deg / 2.0 && right <= middle + occluder.width_deg / 2.0)
      return {};
  }
  const double shift = c_.band == Band::thermal ? c_.misalign_x_px : 0.0;
  const int w = granted_.width;
  const double x0 = std::max(0.0, w / 2.0 + shift + focal_px_ * std::tan(left / degrees));
  const double x1 =
      std::min(static_cast<double>(w), w / 2.0 + shift + focal_px_ * std::tan(right / degrees));
  if (x1 - x0 < 1.0) return {};
  const auto [top, bottom] = target_rows(target);
  return {x0 + 1.0, top + 1.0, x1 - x0, static_cast<double>(bottom - top), true};
}

// A driver keeps only its queue: a reader that fell behind (while the table homed, say) finds the
// newest few frames, the older ones overwritten and counted as dropped, not a backlog to render.
void SimCamera::skip_overwritten_frames() {
  const double since_s = static_cast<double>(rig_.now_ns() - start_ns_) / 1e9 - c_.phase_s;
  if (since_s < 0.0) return;
  const auto newest = static_cast<std::uint64_t>(since_s * frames_per_second());
  if (newest < sequence_ + slots) return;
  const std::uint64_t overwritten = newest - (slots - 1) - sequence_;
  sequence_ += overwritten;
  counters_.dropped += overwritten;
}

NextStatus SimCamera::next(std::int64_t deadline_ns, CameraFrame& frame) {
  skip_overwritten_frames();
  while (true) {
    if (!streaming_) return NextStatus::lost;
    const std::int64_t due =
        start_ns_ + static_cast<std::int64_t>(
                        (c_.phase_s + static_cast<double>(sequence_) / frames_per_second()) * 1e9);
    if (due > deadline_ns) {
      rig_.advance_to(deadline_ns);
      ++counters_.timed_out;
      return NextStatus::timeout;
    }
    rig_.advance_to(due);
    const std::uint64_t k = sequence_++;
    if (random_.uniform() < c_.dropout_probability) {
      ++counters_.dropped;
      continue;
    }
    const int slot = static_cast<int>(k % slots);
    std::uint8_t* out = pixels_.data() + static_cast<std::size_t>(slot) * frame_bytes_;
    const double pointing = rig_.table_angle_at(due);
    render(due, pointing, out);
    last_truth_ = truth_at(rig_.seconds_at(due), pointing);
    if (truth_.size() < truth_.capacity()) truth_.push_back(last_truth_);
    frame.data = out;
    frame.bytes = static_cast<std::uint32_t>(frame_bytes_);
    frame.width = granted_.width;
    frame.height = granted_.height;
    frame.stride = static_cast<std::uint32_t>(granted_.width) * bytes_per_pixel(granted_.format);
    frame.format = granted_.format;
    frame.timestamp_ns = due;
    frame.sequence = k;
    frame.slot = slot;
    frame.flags = gap_since(counters_, dropped_at_delivery_) ? frame_flags::after_gap : 0;
    ++counters_.delivered;
    return NextStatus::frame;
  }
}

void SimCamera::write_truth(const std::filesystem::path& file) const {
  std::ofstream out(file);
  for (const TruthBox& b : truth_) {
    if (b.visible) {
      out << b.x << "," << b.y << "," << b.w << "," << b.h << "\n";
    } else {
      out << "0,0,0,0\n";
    }
  }
  if (!out.flush()) throw std::runtime_error(file.string() + ": cannot write the true boxes");
}

}  // namespace rgbt::drivers::sim
