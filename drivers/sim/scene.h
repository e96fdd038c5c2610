// The simulated world around the rig: a 360° RGB-T panorama (procedural from a seed, or built
// from real aligned pairs) with moving targets (textured in colour, warm in thermal, scripted
// paths, thermal-crossover stretches) and occluders in front of them.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <utility>
#include <vector>

namespace rgbt::drivers::sim {

struct Waypoint {
  double t_s = 0.0;
  double bearing_deg = 0.0;
};

struct SimTarget {
  std::vector<Waypoint>
      path;  // straight between waypoints, held before the first and after the last
  double width_deg = 3.0;
  double top = 0.40;  // rows, as fractions of the height
  double bottom = 0.80;
  double warmth_k = 12.0;                             // above the background behind it
  std::vector<std::pair<double, double>> crossovers;  // [t0, t1): as warm as the background
  double bearing_at(double t_s) const;
  bool crossing_over(double t_s) const;
};

struct SimOccluder {
  double bearing_deg = 0.0;
  double width_deg = 1.5;
};

// A collimator set before the rig to calibrate it: a uniform field with one target at infinity,
// so where the target lands in an image depends on the table's angle alone, in both bands.
struct SimCollimator {
  double bearing_deg = 0.0;
  double row = 0.45;  // as a fraction of the height
  double spot_sigma_px = 2.0;
  double field_grey = 30.0;  // the field behind the target, and the target above it
  double contrast_grey = 150.0;
  double field_k = 293.0;
  double warmth_k = 25.0;
};

struct SceneConfig {
  std::uint64_t seed = 1;
  int height = 240;                // rows; the cameras render at this height
  double pixels_per_degree = 8.0;  // panorama resolution around the full circle
  std::string pairs_folder;        // visible/ and infrared/ aligned pairs, instead of procedural
  std::vector<SimTarget> targets;
  std::vector<SimOccluder> occluders;
  SimCollimator collimator;  // in view only while the rig shows it (Simulator::show_collimator)
};

class Scene {
 public:
  // Throws std::runtime_error naming the folder or image when pairs cannot be read.
  explicit Scene(const SceneConfig& config);

  const SceneConfig& config() const { return config_; }
  // Panorama column of a bearing, wrapped around the circle.
  int column_of(double bearing_deg) const;
  const cv::Mat& visible() const { return visible_; }     // CV_8UC3, 360° wide
  const cv::Mat& temperature() const { return kelvin_; }  // CV_32FC1, kelvin
  // The target's colour texture and its two colours.
  cv::Vec3b target_colour(std::size_t target, double u, double v) const;

 private:
  void generate();
  void load_pairs();

  SceneConfig config_;
  cv::Mat visible_;
  cv::Mat kelvin_;
  std::vector<std::pair<cv::Vec3b, cv::Vec3b>> target_colours_;
};

// The signed difference a − b of two bearings, in (−180, 180].
double bearing_difference(double a_deg, double b_deg);

}  // namespace rgbt::drivers::sim
