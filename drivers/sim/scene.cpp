// Building the panorama and evaluating the targets' scripted paths.
#include "drivers/sim/scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>

#include "base/image_header.h"

namespace rgbt::drivers::sim {
namespace fs = std::filesystem;

double bearing_difference(double a_deg, double b_deg) {
  double d = std::fmod(a_deg - b_deg, 360.0);
  if (d > 180.0) d -= 360.0;
  if (d <= -180.0) d += 360.0;
  return d;
}

double SimTarget::bearing_at(double t_s) const {
  if (path.empty()) return 0.0;
  if (t_s <= path.front().t_s) return path.front().bearing_deg;
  for (std::size_t k = 1; k < path.size(); ++k) {
    if (t_s < path[k].t_s) {
      const double f = (t_s - path[k - 1].t_s) / (path[k].t_s - path[k - 1].t_s);
      return path[k - 1].bearing_deg + f * (path[k].bearing_deg - path[k - 1].bearing_deg);
    }
  }
  return path.back().bearing_deg;
}

bool SimTarget::crossing_over(double t_s) const {
  return std::any_of(crossovers.begin(), crossovers.end(),
                     [t_s](const auto& span) { return t_s >= span.first && t_s < span.second; });
}

Scene::Scene(const SceneConfig& config) : config_(config) {
  if (config_.height < 16 || config_.pixels_per_degree <= 0.0)
    throw std::invalid_argument("scene: height must be at least 16 and pixels_per_degree positive");
  if (config_.pairs_folder.empty()) {
    generate();
  } else {
    load_pairs();
  }
  std::mt19937_64 random(config_.seed ^ 0x7a11e7ULL);
  std::uniform_int_distribution<int> level(30, 225);
  for (std::size_t k = 0; k < config_.targets.size(); ++k) {
    const auto colour = [&] {
      return cv::Vec3b(static_cast<std::uint8_t>(level(random)),
                       static_cast<std::uint8_t>(level(random)),
                       static_cast<std::uint8_t>(level(random)));
    };
    const cv::Vec3b a = colour();
    const cv::Vec3b b = colour();
    target_colours_.emplace_back(
        a, cv::Vec3b(static_cast<std::uint8_t>(255 - a[0]), static_cast<std::uint8_t>(255 - b[1]),
                     static_cast<std::uint8_t>(255 - a[2])));
  }
}

int Scene::column_of(double bearing_deg) const {
  const int width = visible_.cols;
  const int column = static_cast<int>(std::floor(bearing_deg * config_.pixels_per_degree));
  return ((column % width) + width) % width;
}

// A checkerboard of 6 × 8 cells in the target's own coordinates (u, v in [0, 1)).
cv::Vec3b Scene::target_colour(std::size_t target, double u, double v) const {
  const int cell = static_cast<int>(u * 6.0) + static_cast<int>(v * 8.0);
  return cell % 2 == 0 ? target_colours_[target].first : target_colours_[target].second;
}

// Sky above a horizon, ground below, and buildings of random size, colour and temperature.
void Scene::generate() {
  const int width = static_cast<int>(std::lround(360.0 * config_.pixels_per_degree));
  const int h = config_.height;
  const int horizon = h * 2 / 5;
  visible_.create(h, width, CV_8UC3);
  kelvin_.create(h, width, CV_32FC1);
  for (int y = 0; y < h; ++y) {
    const bool sky = y < horizon;
    const auto shade = static_cast<std::uint8_t>(sky ? 200 - 60 * y / horizon : 90 + 40 * y / h);
    visible_.row(y).setTo(sky ? cv::Scalar(235, shade, shade / 2 + 60)
                              : cv::Scalar(shade / 2, shade, shade / 2 + 20));
    kelvin_.row(y).setTo(sky ? 265.0 + 10.0 * y / horizon : 283.0 + 4.0 * y / h);
  }
  std::mt19937_64 random(config_.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int buildings = 90;
  for (int k = 0; k < buildings; ++k) {
    const int left = static_cast<int>(unit(random) * width);
    const int w = 10 + static_cast<int>(unit(random) * 60);
    const int top = horizon - static_cast<int>(unit(random) * horizon * 0.8);
    const cv::Scalar colour(40 + unit(random) * 180, 40 + unit(random) * 180,
                            40 + unit(random) * 180);
    const double warm = 284.0 + unit(random) * 14.0;
    for (int part = 0; part < 2; ++part) {  // drawn twice across the seam so the circle closes
      const cv::Rect box(left - part * width, top, w, horizon + h / 5 - top);
      cv::rectangle(visible_, box, colour, cv::FILLED);
      cv::rectangle(kelvin_, box, cv::Scalar(warm), cv::FILLED);
      for (int window = box.y + 4; window + 6 < box.y + box.height; window += 12) {
        const cv::Rect pane(box.x + 3, window, std::max(2, w / 4), 6);
        cv::rectangle(visible_, pane, colour * 0.5, cv::FILLED);
        cv::rectangle(kelvin_, pane, cv::Scalar(warm + 3.0), cv::FILLED);
      }
    }
  }
}

// Aligned pairs side by side around the circle, each scaled to the scene's height.
void Scene::load_pairs() {
  const fs::path folder = config_.pairs_folder;
  std::vector<fs::path> visible_files;
  if (fs::is_directory(folder / "visible")) {
    for (const auto& entry : fs::directory_iterator(folder / "visible"))
      visible_files.push_back(entry.path());
  }
  std::sort(visible_files.begin(), visible_files.end());
  if (visible_files.empty())
    throw std::runtime_error(folder.string() + ": no visible/ images to build the scene from");
  const int width = static_cast<int>(std::lround(360.0 * config_.pixels_per_degree));
  std::vector<cv::Mat> colours;
  std::vector<cv::Mat> greys;
  int filled = 0;
  for (std::size_t k = 0; filled < width; k = (k + 1) % visible_files.size()) {
    const fs::path infrared = folder / "infrared" / visible_files[k].filename();
    base::refuse_oversized_image(visible_files[k]);
    base::refuse_oversized_image(infrared);
    const cv::Mat colour = cv::imread(visible_files[k].string(), cv::IMREAD_COLOR);
    const cv::Mat grey = cv::imread(infrared.string(), cv::IMREAD_GRAYSCALE);
    if (colour.empty() || grey.empty() || colour.size() != grey.size())
      throw std::runtime_error(infrared.string() + ": no aligned infrared image for " +
                               visible_files[k].string());
    const cv::Size size(colour.cols * config_.height / colour.rows, config_.height);
    cv::Mat c;
    cv::Mat g;
    cv::resize(colour, c, size, 0, 0, cv::INTER_AREA);
    cv::resize(grey, g, size, 0, 0, cv::INTER_AREA);
    colours.push_back(c);
    greys.push_back(g);
    filled += size.width;
  }
  cv::Mat all_colour;
  cv::Mat all_grey;
  cv::hconcat(colours, all_colour);
  cv::hconcat(greys, all_grey);
  visible_ = all_colour.colRange(0, width).clone();
  // 8-bit thermal grey as a 260–311 K scene.
  all_grey.colRange(0, width).convertTo(kelvin_, CV_32F, 0.2, 260.0);
}

}  // namespace rgbt::drivers::sim
