// A simulated CCD or thermal camera: renders the scene's field of view at the table's angle at
// each frame's exposure time, with noise, motion blur from the table's turn during the exposure,
// thermal gain, an optional misalignment, and dropouts; keeps the target's true box for every
// frame.
#pragma once

#include <array>
#include <filesystem>
#include <utility>
#include <vector>

#include "drivers/camera/camera.h"
#include "drivers/sim/simulator.h"
#include "rt/seeded_random.h"

namespace rgbt::drivers::sim {

enum class Band { visible, thermal };

struct SimCameraConfig {
  Band band = Band::visible;
  double hfov_deg = 40.0;
  double phase_s = 0.0;              // when the first frame is exposed, after start()
  double exposure_s = 0.010;         // motion blur is the table's travel over this time
  double noise = 2.0;                // visible: grey levels; thermal: kelvin
  double counts_per_kelvin = 100.0;  // thermal gain: Y16 counts = offset + gain · (T − 250 K)
  double counts_offset = 2000.0;
  double misalign_x_px = 0.0;  // the thermal camera's lens offset from the CCD's, its own pixels
  double misalign_y_px = 0.0;
  int height = 0;    // rows, when not the scene's (a thermal core beside the CCD)
  double fps = 0.0;  // a rate that is not a whole number (a Lepton's 8.7 Hz); 0: the granted one
  // The focal length, in pixels, of the lens the scene's rows were drawn for (the CCD's), so a
  // camera of another lens or height looks at the same elevations; 0: this camera's own.
  double scene_focal_px = 0.0;
  double dropout_probability = 0.0;
  std::uint64_t seed = 1;
  std::size_t truth_capacity = 1 << 16;
};

// A target's box in one frame, RGBT234-style (1-based x, y, w, h); absent when out of view.
struct TruthBox {
  double x = 0.0;
  double y = 0.0;
  double w = 0.0;
  double h = 0.0;
  bool visible = false;
};

class SimCamera final : public Camera {
 public:
  SimCamera(Simulator& rig, const SimCameraConfig& config);

  // Width and fps come from `config`, the height is the scene's unless SimCameraConfig gives one;
  // visible frames are BGR24, thermal Y16.
  void configure(const CameraConfig& config) override;
  const CameraConfig& granted() const override { return granted_; }
  void start() override;
  NextStatus next(std::int64_t deadline_ns, CameraFrame& frame) override;
  void release(const CameraFrame&) override {}
  void stop() override { streaming_ = false; }
  const CameraCounters& counters() const override { return counters_; }
  std::string identity() const override {
    return c_.band == Band::visible ? "simulated CCD" : "simulated thermal camera";
  }

  double focal_px() const { return focal_px_; }
  // The first target's box in the frame delivered last.
  const TruthBox& last_truth() const { return last_truth_; }
  // Its box in each delivered frame, in delivery order: the first `truth_capacity` frames,
  // kept in memory reserved at configure() so delivering a frame allocates nothing.
  const std::vector<TruthBox>& truth() const { return truth_; }
  // One "x,y,w,h" line per delivered frame ("0,0,0,0" when out of view), as RGBT234 stores it.
  void write_truth(const std::filesystem::path& file) const;

 private:
  static constexpr int slots = 3;
  std::size_t channels() const { return c_.band == Band::visible ? 3 : 1; }
  int row_shift() const;
  // This camera's row `y` → the scene's row it looks at, and back: the two lenses' focal lengths
  // in proportion about the frames' centres, and the lens offset as whole rows.
  double scene_row(double y) const;
  double own_row(double scene_y) const;
  // A target's top and bottom rows in this camera.
  std::pair<int, int> target_rows(const SimTarget& target) const;
  double frames_per_second() const { return c_.fps > 0.0 ? c_.fps : granted_.fps; }
  void aim(double angle_deg);
  void draw_background();
  void draw_targets(double t_s);
  void draw_collimator(double pointing_deg);
  void skip_overwritten_frames();
  void blur(double travel_deg);
  void render(std::int64_t exposure_ns, double pointing_deg, std::uint8_t* out);
  TruthBox truth_at(double t_s, double pointing_deg) const;

  Simulator& rig_;
  SimCameraConfig c_;
  CameraConfig granted_;
  double focal_px_ = 0.0;
  std::size_t frame_bytes_ = 0;
  std::vector<std::uint8_t> pixels_;  // `slots` frames
  std::vector<int> columns_;          // panorama column of each image column, this frame
  std::vector<double> bearings_;
  std::vector<float> canvas_;  // the frame in scene units: grey levels or kelvin
  std::vector<float> row_;     // a row while blurring
  std::vector<float> noise_;   // a repeating noise texture, offset at random each frame
  std::vector<TruthBox> truth_;
  TruthBox last_truth_;
  bool streaming_ = false;
  std::uint64_t sequence_ = 0;
  std::int64_t start_ns_ = 0;
  rt::SeededRandom random_;
  CameraCounters counters_;
  std::uint64_t dropped_at_delivery_ = 0;
};

}  // namespace rgbt::drivers::sim
