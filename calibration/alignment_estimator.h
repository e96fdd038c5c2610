// The drift estimator: measures, on a live CCD frame and thermal frame of the same scene, the
// residual translation between the two bands from the edges both of them see.
#pragma once

#include <array>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

namespace rgbt::calibration {

struct AlignmentEstimatorConfig {
  int width = 0;  // of the frames estimate() is given
  int height = 0;
  int search_px = 12;           // largest |dx|, |dy| looked for, in frame pixels
  int decimation = 1;           // work at 1/decimation of the frame size (2 in the rig loop)
  double min_confidence = 0.2;  // below it an estimate is not valid
};

// The translation that carries the thermal frame onto the CCD frame: what the thermal camera
// sees at pixel p, the CCD sees at p + (dx, dy).
struct AlignmentShift {
  double dx = 0.0;
  double dy = 0.0;
  double confidence = 0.0;  // in [0, 1]
  bool valid = false;
  const char* reason = "";  // why the estimate is not valid; empty when it is
};

// Every buffer is sized by the constructor, so neither estimate() nor its stages allocate, and they
// can run inside the real-time loop.
class AlignmentEstimator {
 public:
  // Throws std::invalid_argument naming the field when the configuration cannot work.
  explicit AlignmentEstimator(const AlignmentEstimatorConfig& config);

  // visible: CV_8UC3 (BGR) or CV_8UC1; infrared: CV_8UC1 or CV_16UC1, both of the configured
  // size, else std::invalid_argument.
  AlignmentShift estimate(const cv::Mat& visible, const cv::Mat& infrared);

  // The same estimate in stages of at most about half a millisecond at 640x480
  // (docs/calibration.md), so that the rig loop spreads it over cycles instead of lengthening one:
  // start() copies the frames (the caller may release them then) and each advance() runs the next
  // stage, returning true once result() holds the estimate.
  void start(const cv::Mat& visible, const cv::Mat& infrared);
  bool advance();
  bool under_way() const { return stage_ != Stage::done; }
  const AlignmentShift& result() const { return result_; }

 private:
  // Each band goes through the first six in turn, the CCD's first; then the search.
  enum class Stage {
    grey,
    smoothed_grey,
    gradient,
    local_rows,
    contrast,
    features,
    coarse_search,
    refinement,
    done
  };
  // How a refinement step came out: the shift's change, in level pixels, and the correlation
  // coefficient where it started.
  struct Step {
    double dx = 0.0;
    double dy = 0.0;
    double correlation = -1.0;
    bool ok = false;
  };
  // One pyramid level of both bands' edge-strength maps.
  struct Level {
    int width = 0;
    int height = 0;
    double scale = 1.0;  // frame pixels per level pixel
    double reach = 0.0;  // the largest |shift| tried, in level pixels: the search range and a bit
    int margin = 0;      // pixels left out at each side, so a shift within reach stays on the map
    std::vector<float> visible;
    std::vector<float> infrared;
    std::vector<float> warped;  // the thermal map at the shift being tried
    double n = 0.0;             // the CCD map's pixel count, mean and variance over the region
    double mean_r = 0.0;
    double rr = 0.0;

    void measure_visible();
    void warp_infrared(double sx, double sy);
    Step step(double sx, double sy);
  };
  // A shift in level pixels and how well the bands correlate there.
  struct Candidate {
    double x = 0.0;
    double y = 0.0;
    double correlation = -1.0;
  };
  // What a band's frame becomes, stage by stage: copied, grey at the working size, then its edge
  // map on the finest level.
  struct Band {
    std::vector<std::uint8_t> bytes;  // the frame as start() was given it, sized for the largest
    cv::Mat frame;                    // over `bytes`
    std::vector<float> grey;
    double mean_gradient = 0.0;
    const char* flat = "";  // the reason an estimate ends when this band has no structure
  };
  // Where a candidate's refinement stands after a step on its level.
  enum class Refined { going, settled, lost };

  void check_frames(const cv::Mat& visible, const cv::Mat& infrared) const;
  std::vector<float>& edges_of(std::size_t band);
  void run_band_stage();
  int grey_parts(const Band& band) const;
  void load_grey(Band& band, int part);
  void smooth_grey(Band& band);
  void take_gradient(Band& band, std::vector<float>& edges);
  void sum_local_rows(std::vector<float>& edges);
  void divide_by_local_contrast(Band& band, std::vector<float>& edges);
  void smooth_features(std::vector<float>& edges);
  void build_pyramids();
  void coarse_search();
  static Refined refine_step(Level& level, Candidate& candidate, int steps_taken);
  void start_refinement();
  void refine_some();
  void end_candidates();
  void descend();
  void finish(const char* reason);
  AlignmentShift judge(const Candidate& best) const;

  AlignmentEstimatorConfig c_;
  int coarse_ = 0;  // the level searched exhaustively
  int coarse_radius_ = 0;
  std::vector<Level> levels_;
  std::array<Band, 2> bands_;  // the CCD's, the thermal camera's
  std::vector<float> scratch_;
  std::vector<float> row_;      // one frame row's grey levels while decimating
  std::vector<float> columns_;  // running column sums of the local-contrast box
  std::vector<float> scores_;   // the coarse search's correlation at each integer shift
  std::vector<Candidate> candidates_;
  Candidate best_;             // the refinement's shift so far
  std::size_t candidate_ = 0;  // the coarse candidate being refined; past the last: best_
  std::size_t level_ = 0;      // the level being refined on
  int steps_ = 0;              // the steps taken there by this candidate
  Stage stage_ = Stage::done;
  std::size_t band_ = 0;  // the band a band stage works on
  int part_ = 0;          // the grey image's row band being made
  AlignmentShift result_;
};

}  // namespace rgbt::calibration
