// Renders a scripted RGB-T sequence whose ground truth is known exactly, for testing the toolkit.
#include "eval/synthetic_sequence.h"

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdlib>
#include <numbers>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/image_folder.h"
#include "eval/box_file.h"
#include "eval/sequence_images.h"

namespace rgbt::eval {
namespace fs = std::filesystem;
namespace {

constexpr int smallest_side = 96;
constexpr double pi = std::numbers::pi;

// The target at scale 1, as it appears in the first frame.
constexpr double target_width = 28.0;
constexpr double target_height = 44.0;
constexpr double scale_swing = 0.15;
// Pixels per frame: faster than this and the path is scaled down around the frame's centre.
constexpr double fastest_step = 3.5;

constexpr double sensor_noise = 3.0;
constexpr double low_light_gain = 0.25;
constexpr double low_light_extra_noise = 5.0;
constexpr int light_ramp_frames = 4;

constexpr double background_heat = 75.0;
constexpr double thermal_noise = 2.5;
// The silhouette's edge is still clearly warmer than the background, so the box is tight in
// infrared too; the falloff towards it is what makes the target look like a warm body.
constexpr double target_edge_heat = 140.0;
constexpr double target_core_heat = 225.0;

constexpr double occlusion_centre = 0.7;
constexpr int occlusion_frames = 7;
constexpr double occluder_heat = 40.0;

// Saturated colours the muted background never draws, so the target is the distinctive thing.
const cv::Vec3b target_body(30, 120, 240);
const cv::Vec3b target_stripe(190, 170, 20);
const cv::Vec3b target_rim(60, 20, 90);
const cv::Vec3b target_core(70, 230, 250);
const cv::Scalar occluder_colour(170, 95, 45);
const cv::Scalar occluder_edge(110, 55, 25);

// Distributions computed from the engine's raw output: the standard library's own ones may
// differ between implementations, and the sequence must be the same bytes everywhere.
class Random {
 public:
  explicit Random(std::uint32_t seed) : engine_(seed), normal_table_(1 << 16) {
    for (float& value : normal_table_) value = static_cast<float>(normal());
  }

  double uniform() { return static_cast<double>(engine_()) / 4294967296.0; }
  double between(double low, double high) { return low + (high - low) * uniform(); }

  double normal() {
    const double radius = std::sqrt(-2.0 * std::log(1.0 - uniform()));
    return radius * std::cos(2.0 * pi * uniform());
  }

  // Sensor noise takes hundreds of thousands of draws a frame; one engine call picking a
  // pre-drawn normal keeps that cheap, and the table is fine-grained enough to look Gaussian.
  float quick_normal() { return normal_table_[engine_() >> 16]; }

  cv::Point point_in(const cv::Size& size) {
    return {static_cast<int>(uniform() * size.width), static_cast<int>(uniform() * size.height)};
  }

 private:
  std::mt19937 engine_;
  std::vector<float> normal_table_;
};

void check_spec(const SyntheticSequenceSpec& spec) {
  if (spec.frames < 2) throw std::invalid_argument("a synthetic sequence needs at least 2 frames");
  if (!(spec.zoom > 0.0) || !std::isfinite(spec.zoom)) {
    throw std::invalid_argument("a synthetic sequence's zoom must be a positive factor");
  }
  if (spec.width < smallest_side || spec.height < smallest_side) {
    throw std::invalid_argument("a synthetic sequence needs images of at least 96x96 pixels");
  }
}

// Clutter keeps the same density whatever the image size.
int clutter_count(const cv::Size& size, int per_320x240) {
  return std::max(1, per_320x240 * size.area() / (320 * 240));
}

cv::Scalar muted_colour(Random& random) {
  const double grey = random.between(60.0, 190.0);
  return {grey + random.between(-30.0, 30.0), grey + random.between(-30.0, 30.0),
          grey + random.between(-30.0, 30.0)};
}

cv::Size random_axes(Random& random, double low, double high) {
  return {static_cast<int>(random.between(low, high)), static_cast<int>(random.between(low, high))};
}

// Fine luminance texture, like foliage or asphalt, so the background is not flat colour.
cv::Mat grain(const cv::Size& size, Random& random) {
  cv::Mat field(size, CV_32F);
  float* value = field.ptr<float>();
  for (std::size_t i = 0; i < field.total(); ++i) value[i] = 12.0f * random.quick_normal();
  cv::GaussianBlur(field, field, cv::Size(), 0.8);
  cv::Mat colour;
  cv::merge(std::vector<cv::Mat>{field, field, field}, colour);
  return colour;
}

cv::Mat visible_background(const cv::Size& size, Random& random) {
  cv::Mat scene(size, CV_8UC3, muted_colour(random));
  for (int i = 0; i < clutter_count(size, 30); ++i) {
    cv::ellipse(scene, random.point_in(size), random_axes(random, 10.0, 45.0),
                random.between(0.0, 180.0), 0.0, 360.0, muted_colour(random), cv::FILLED);
  }
  cv::GaussianBlur(scene, scene, cv::Size(), 6.0);
  // Hard edges on top of the soft blobs: the structure a tracker's features can latch on to.
  for (int i = 0; i < clutter_count(size, 10); ++i) {
    const cv::Point corner = random.point_in(size);
    cv::rectangle(scene, cv::Rect(corner, random_axes(random, 8.0, 50.0)), muted_colour(random),
                  cv::FILLED);
  }
  for (int i = 0; i < clutter_count(size, 6); ++i) {
    cv::line(scene, random.point_in(size), random.point_in(size), muted_colour(random), 2);
  }
  cv::Mat textured;
  scene.convertTo(textured, CV_32FC3);
  textured += grain(size, random);
  textured.convertTo(scene, CV_8UC3);
  return scene;
}

// A static warm object with a soft falloff, smaller than the target: a distractor in infrared.
void add_warm_spot(cv::Mat& heat, Random& random) {
  const cv::Point centre = random.point_in(heat.size());
  const double radius_x = random.between(5.0, 10.0);
  const double radius_y = random.between(5.0, 12.0);
  const double warmth = random.between(70.0, 110.0);
  // Far enough out that the falloff has faded well below the thermal noise.
  const int reach_x = static_cast<int>(2.5 * radius_x);
  const int reach_y = static_cast<int>(2.5 * radius_y);
  const cv::Rect around(centre.x - reach_x, centre.y - reach_y, 2 * reach_x + 1, 2 * reach_y + 1);
  const cv::Rect inside = around & cv::Rect(cv::Point(), heat.size());
  for (int row = inside.y; row < inside.br().y; ++row) {
    for (int col = inside.x; col < inside.br().x; ++col) {
      const double u = (col - centre.x) / radius_x;
      const double v = (row - centre.y) / radius_y;
      heat.at<float>(row, col) += static_cast<float>(warmth * std::exp(-(u * u + v * v)));
    }
  }
}

cv::Mat infrared_background(const cv::Size& size, Random& random) {
  cv::Mat heat(size, CV_32F, cv::Scalar(background_heat));
  // Sun-warmed and shaded patches: broad, gentle temperature variation.
  for (int i = 0; i < clutter_count(size, 12); ++i) {
    cv::ellipse(heat, random.point_in(size), random_axes(random, 20.0, 60.0),
                random.between(0.0, 180.0), 0.0, 360.0,
                cv::Scalar(background_heat + random.between(-25.0, 25.0)), cv::FILLED);
  }
  cv::GaussianBlur(heat, heat, cv::Size(), 12.0);
  for (int i = 0; i < clutter_count(size, 4); ++i) add_warm_spot(heat, random);
  cv::Mat grey;
  heat.convertTo(grey, CV_8U);
  return grey;
}

struct Pose {
  double centre_x = 0.0;
  double centre_y = 0.0;
  double scale = 1.0;
};

double progress(int frame, int frames) { return frame / static_cast<double>(frames - 1); }

// The path's shape before it is fitted to the image: one sweep across while bobbing once.
cv::Point2d unit_path(double t) { return {-std::cos(pi * t), std::sin(2.0 * pi * t)}; }

double scale_at(double t, int frame, double zoom) {
  return (1.0 + scale_swing * std::sin(2.0 * pi * t)) * std::pow(zoom, frame);
}

// The largest the swing and the zoom make the target, as a multiple of its first size.
double largest_scale(const SyntheticSequenceSpec& spec) {
  return (1.0 + scale_swing) * std::max(1.0, std::pow(spec.zoom, spec.frames - 1));
}

// Half the room the path may swing through on one axis: the largest target, its infrared
// shift and a pixel of rounding either side must stay inside the image.
double swing_room(int side, double target_side, double largest, int infrared_shift) {
  const double room = side / 2.0 - (target_side * largest / 2.0 + std::abs(infrared_shift) + 2.0);
  if (room < 0.0) {
    throw std::invalid_argument(
        "the infrared offset or the zoom leaves the synthetic target no room");
  }
  return room;
}

std::vector<Pose> plan_poses(const SyntheticSequenceSpec& spec) {
  const double largest = largest_scale(spec);
  const double room_x = swing_room(spec.width, target_width, largest, spec.infrared_dx);
  const double room_y = swing_room(spec.height, target_height, largest, spec.infrared_dy);
  double longest_step = 0.0;
  for (int frame = 1; frame < spec.frames; ++frame) {
    const cv::Point2d step =
        unit_path(progress(frame, spec.frames)) - unit_path(progress(frame - 1, spec.frames));
    longest_step = std::max(longest_step, std::hypot(room_x * step.x, room_y * step.y));
  }
  const double swing = longest_step > fastest_step ? fastest_step / longest_step : 1.0;
  std::vector<Pose> poses;
  for (int frame = 0; frame < spec.frames; ++frame) {
    const double t = progress(frame, spec.frames);
    const cv::Point2d unit = unit_path(t);
    poses.push_back({spec.width / 2.0 + swing * room_x * unit.x,
                     spec.height / 2.0 + swing * room_y * unit.y, scale_at(t, frame, spec.zoom)});
  }
  return poses;
}

// The smallest box holding every pixel drawn, in the benchmarks' 1-based convention.
class PixelBounds {
 public:
  void include(int col, int row) {
    left_ = std::min(left_, col);
    right_ = std::max(right_, col);
    top_ = std::min(top_, row);
    bottom_ = std::max(bottom_, row);
  }

  Box box() const {
    return Box{left_ + 1.0, top_ + 1.0, right_ - left_ + 1.0, bottom_ - top_ + 1.0};
  }

 private:
  int left_ = INT_MAX;
  int right_ = INT_MIN;
  int top_ = INT_MAX;
  int bottom_ = INT_MIN;
};

// (u, v) are the target's own coordinates, its silhouette's edge at radius 1: the pattern
// moves and scales with it.
cv::Vec3b target_colour(double u, double v, double radius) {
  if (radius > 0.86) return target_rim;
  if (radius < 0.22) return target_core;
  const double band = 3.0 * u + 2.0 * v;
  return band - std::floor(band) < 0.4 ? target_stripe : target_body;
}

unsigned char target_heat(double radius) {
  return cv::saturate_cast<unsigned char>(target_core_heat -
                                          (target_core_heat - target_edge_heat) * radius * radius);
}

// Draws the target, a rounded rectangle (a superellipse), into both bands; the infrared copy
// uses the same pixels shifted whole, so the two boxes differ by exactly the offset.
Box draw_target(const Pose& pose, const SyntheticSequenceSpec& spec, cv::Mat& visible,
                cv::Mat& infrared) {
  const double half_width = target_width * pose.scale / 2.0;
  const double half_height = target_height * pose.scale / 2.0;
  const int left = static_cast<int>(std::floor(pose.centre_x - half_width));
  const int right = static_cast<int>(std::ceil(pose.centre_x + half_width));
  const int top = static_cast<int>(std::floor(pose.centre_y - half_height));
  const int bottom = static_cast<int>(std::ceil(pose.centre_y + half_height));
  PixelBounds bounds;
  for (int row = top; row <= bottom; ++row) {
    const double v = (row + 0.5 - pose.centre_y) / half_height;
    for (int col = left; col <= right; ++col) {
      const double u = (col + 0.5 - pose.centre_x) / half_width;
      const double radius = std::sqrt(std::sqrt(u * u * u * u + v * v * v * v));
      if (radius > 1.0) continue;
      visible.at<cv::Vec3b>(row, col) = target_colour(u, v, radius);
      infrared.at<unsigned char>(row + spec.infrared_dy, col + spec.infrared_dx) =
          target_heat(radius);
      bounds.include(col, row);
    }
  }
  return bounds.box();
}

Box shifted(const Box& box, int dx, int dy) { return Box{box.x + dx, box.y + dy, box.w, box.h}; }

// How far the occluder has crossed the target, for the few frames it is in front of it.
std::optional<double> occluder_crossing(int frame, int frames) {
  const int first =
      static_cast<int>(std::lround(occlusion_centre * (frames - 1))) - occlusion_frames / 2;
  const int into = frame - first;
  if (into < 0 || into >= occlusion_frames) return std::nullopt;
  return into / static_cast<double>(occlusion_frames - 1);
}

// A bar half the target's width, sliding across its middle: about half the target is hidden.
void draw_occluder(const Pose& pose, double crossing, const SyntheticSequenceSpec& spec,
                   cv::Mat& visible, cv::Mat& infrared) {
  const double width = target_width * pose.scale;
  const double height = target_height * pose.scale;
  const double centre_x = pose.centre_x + (crossing - 0.5) * 0.8 * width;
  const cv::Rect bar(static_cast<int>(std::lround(centre_x - width / 4.0)),
                     static_cast<int>(std::lround(pose.centre_y - 0.8 * height)),
                     static_cast<int>(std::lround(width / 2.0)),
                     static_cast<int>(std::lround(1.6 * height)));
  cv::rectangle(visible, bar, occluder_colour, cv::FILLED);
  cv::rectangle(visible, bar, occluder_edge, 2);
  cv::rectangle(infrared, bar + cv::Point(spec.infrared_dx, spec.infrared_dy),
                cv::Scalar(occluder_heat), cv::FILLED);
}

// 0 in daylight, 1 through the middle third, ramping over a few frames either side.
double darkness(int frame, int frames) {
  const int start = frames / 3;
  const int end = 2 * frames / 3;
  const double rising = (frame - start + 1) / static_cast<double>(light_ramp_frames);
  const double falling = (end - frame) / static_cast<double>(light_ramp_frames);
  return std::clamp(std::min(rising, falling), 0.0, 1.0);
}

void expose(cv::Mat& image, double gain, double noise, Random& random) {
  unsigned char* value = image.ptr<unsigned char>();
  const std::size_t count = image.total() * image.channels();
  const float g = static_cast<float>(gain);
  const float sigma = static_cast<float>(noise);
  for (std::size_t i = 0; i < count; ++i) {
    value[i] = cv::saturate_cast<unsigned char>(static_cast<float>(value[i]) * g +
                                                sigma * random.quick_normal());
  }
}

}  // namespace

void write_synthetic_sequence(const fs::path& directory, const SyntheticSequenceSpec& spec) {
  check_spec(spec);
  const std::vector<Pose> poses = plan_poses(spec);
  Random random(spec.seed);
  const cv::Size size(spec.width, spec.height);
  const cv::Mat visible_scene = visible_background(size, random);
  const cv::Mat infrared_scene = infrared_background(size, random);
  fs::create_directories(directory / "visible");
  fs::create_directories(directory / "infrared");
  std::vector<Box> visible_boxes;
  std::vector<Box> infrared_boxes;
  for (int frame = 0; frame < spec.frames; ++frame) {
    cv::Mat visible = visible_scene.clone();
    cv::Mat infrared = infrared_scene.clone();
    const Pose& pose = poses[frame];
    const Box box = draw_target(pose, spec, visible, infrared);
    if (const std::optional<double> crossing = occluder_crossing(frame, spec.frames)) {
      draw_occluder(pose, *crossing, spec, visible, infrared);
    }
    const double dark = darkness(frame, spec.frames);
    expose(visible, 1.0 - (1.0 - low_light_gain) * dark,
           sensor_noise + low_light_extra_noise * dark, random);
    expose(infrared, 1.0, thermal_noise, random);
    write_png(directory / "visible" / base::rgbt234_image_name(frame + 1, "v"), visible);
    write_png(directory / "infrared" / base::rgbt234_image_name(frame + 1, "i"), infrared);
    visible_boxes.push_back(box);
    infrared_boxes.push_back(shifted(box, spec.infrared_dx, spec.infrared_dy));
  }
  write_boxes(directory / "visible.txt", visible_boxes);
  write_boxes(directory / "infrared.txt", infrared_boxes);
  write_boxes(directory / "init.txt", visible_boxes);
}

}  // namespace rgbt::eval
