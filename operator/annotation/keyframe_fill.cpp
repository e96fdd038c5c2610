// Fills the frames between two keyframes, by the tracker both ways or by interpolation.
#include "operator/annotation/keyframe_fill.h"

#include <Eigen/Core>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include "tracker/registry.h"

namespace rgbt::op {

namespace {

// (a·(n−k) + b·k) / n: exact in doubles for whole-pixel boxes, where a + (b − a)·k/n rounds.
Box blend(const Box& a, const Box& b, std::size_t k, std::size_t n) {
  const double wa = static_cast<double>(n - k);
  const double wb = static_cast<double>(k);
  const double total = static_cast<double>(n);
  return Box{(a.x * wa + b.x * wb) / total, (a.y * wa + b.y * wb) / total,
             (a.w * wa + b.w * wb) / total, (a.h * wa + b.h * wb) / total};
}

void check_keyframes(const std::vector<Box>& boxes, std::size_t first, std::size_t last) {
  if (last >= boxes.size())
    throw std::invalid_argument("keyframe " + std::to_string(last + 1) +
                                " is past the last frame " + std::to_string(boxes.size()));
  if (last <= first)
    throw std::invalid_argument("keyframe " + std::to_string(last + 1) + " is not after keyframe " +
                                std::to_string(first + 1));
  for (const std::size_t k : {first, last}) {
    if (!is_valid(boxes[k]))
      throw std::invalid_argument("keyframe " + std::to_string(k + 1) + " has no box");
  }
}

// The tracker's boxes for frames from..to (inclusive, either direction), started on `from`.
std::vector<Box> run(const std::string& name, const FrameSource& frames, const Box& start,
                     std::size_t from, std::size_t to) {
  const std::unique_ptr<Tracker> tracker = make_tracker(name);
  tracker->init(frames(from), start);
  std::vector<Box> boxes{start};
  const bool forward = to > from;
  for (std::size_t k = from; k != to;) {
    k = forward ? k + 1 : k - 1;
    boxes.push_back(tracker->update(frames(k)).box);
  }
  return boxes;
}

// The quantities that move smoothly: centre x, centre y, width, height.
using Placement = Eigen::Vector4d;

Placement placement_of(const Box& box) { return {centre_x(box), centre_y(box), box.w, box.h}; }

Box box_at(const Placement& p) { return Box{p[0] - p[2] / 2.0, p[1] - p[3] / 2.0, p[2], p[3]}; }

double centre_distance(const Placement& a, const Placement& b) {
  return std::hypot(a[0] - b[0], a[1] - b[1]);
}

// How far a run's box may stray from the fill before its weight falls, and the smoothness's
// scale: a turn as sharp as the runs' median costs as much as a miss of this many pixels.
// docs/annotation.md gives the sweep that set them.
constexpr double trusted_miss_px = 1.0;
constexpr double smoothing_px = 1.5;
// Below this the runs' acceleration is their jitter's, not the target's (px a frame squared).
constexpr double least_acceleration = 0.1;
constexpr int solves = 6;  // and five reweighings between them

// The median of |c(k-1) - 2 c(k) + c(k+1)| over both runs' centres: how sharply the target turns
// between these keyframes, robust to the frames where one run lost it.
double median_acceleration(const std::array<std::vector<Box>, 2>& runs) {
  std::vector<double> turns;
  for (const std::vector<Box>& run : runs) {
    for (std::size_t k = 1; k + 1 < run.size(); ++k) {
      if (!is_valid(run[k - 1]) || !is_valid(run[k]) || !is_valid(run[k + 1])) continue;
      const Placement turn =
          placement_of(run[k - 1]) - 2.0 * placement_of(run[k]) + placement_of(run[k + 1]);
      turns.push_back(std::hypot(turn[0], turn[1]));
    }
  }
  if (turns.empty()) return least_acceleration;
  const auto middle = turns.begin() + static_cast<std::ptrdiff_t>(turns.size() / 2);
  std::nth_element(turns.begin(), middle, turns.end());
  return std::max(*middle, least_acceleration);
}

// The placements of frames 1..n-1 closest to the runs' boxes (each weighed by `weights`) with the
// least acceleration, frames 0 and n held at the keyframes: a banded least-squares solve.
std::vector<Placement> smoothest_fit(const Placement& first, const Placement& last,
                                     const std::array<std::vector<Box>, 2>& runs,
                                     const std::array<std::vector<double>, 2>& weights,
                                     double smoothness) {
  const auto n = static_cast<Eigen::Index>(runs[0].size() - 1);
  // Row k - 1 is frame k's turn, x(k-1) - 2 x(k) + x(k+1), over frames 0..n.
  std::vector<Eigen::Triplet<double>> entries;
  for (Eigen::Index k = 1; k < n; ++k) {
    entries.emplace_back(k - 1, k - 1, 1.0);
    entries.emplace_back(k - 1, k, -2.0);
    entries.emplace_back(k - 1, k + 1, 1.0);
  }
  Eigen::SparseMatrix<double> turns(n - 1, n + 1);
  turns.setFromTriplets(entries.begin(), entries.end());
  const Eigen::SparseMatrix<double> inner = turns.middleCols(1, n - 1);
  const Eigen::MatrixX4d held = Eigen::VectorXd(turns.col(0)) * first.transpose() +
                                Eigen::VectorXd(turns.col(n)) * last.transpose();
  Eigen::SparseMatrix<double> normal = smoothness * inner.transpose() * inner;
  Eigen::MatrixX4d right = -smoothness * (inner.transpose() * held);
  for (Eigen::Index k = 1; k < n; ++k) {
    for (std::size_t r = 0; r < runs.size(); ++r) {
      const double w = weights[r][static_cast<std::size_t>(k)];
      if (w == 0.0) continue;
      normal.coeffRef(k - 1, k - 1) += w;
      right.row(k - 1) += w * placement_of(runs[r][static_cast<std::size_t>(k)]).transpose();
    }
  }
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(normal);
  if (solver.info() != Eigen::Success) throw std::runtime_error("keyframe fill: singular system");
  const Eigen::MatrixX4d solved = solver.solve(right);
  std::vector<Placement> fit;
  for (Eigen::Index k = 0; k < n - 1; ++k) fit.emplace_back(solved.row(k).transpose());
  return fit;
}

// The runs' boxes smoothed into one track: a run weighs most near the keyframe it started from,
// and a box whose centre is far off the track is weighed down between rounds, so where one run
// has lost the target the other and the smooth path between the keyframes carry the fill.
std::vector<Box> smoothed_runs(const Box& first, const Box& last,
                               const std::array<std::vector<Box>, 2>& runs) {
  const std::size_t n = runs[0].size() - 1;
  std::array<std::vector<double>, 2> nearness{std::vector<double>(n + 1),
                                              std::vector<double>(n + 1)};
  for (std::size_t k = 0; k <= n; ++k) {
    nearness[0][k] = is_valid(runs[0][k]) ? static_cast<double>(n - k) / static_cast<double>(n) : 0;
    nearness[1][k] = is_valid(runs[1][k]) ? static_cast<double>(k) / static_cast<double>(n) : 0;
  }
  const double smoothness = std::pow(smoothing_px / median_acceleration(runs), 2);
  std::array<std::vector<double>, 2> weights = nearness;
  std::vector<Placement> fit;
  for (int round = 0;; ++round) {
    fit = smoothest_fit(placement_of(first), placement_of(last), runs, weights, smoothness);
    if (round + 1 == solves) break;
    for (std::size_t r = 0; r < runs.size(); ++r) {
      for (std::size_t k = 1; k < n; ++k) {
        if (nearness[r][k] == 0.0) continue;  // a run without a box there
        const double miss = centre_distance(placement_of(runs[r][k]), fit[k - 1]);
        const double trust = miss <= trusted_miss_px ? 1.0 : std::pow(trusted_miss_px / miss, 2);
        weights[r][k] = nearness[r][k] * trust;
      }
    }
  }
  std::vector<Box> boxes;
  for (const Placement& p : fit) boxes.push_back(box_at(p));
  return boxes;
}

}  // namespace

void interpolate_between(std::vector<Box>& boxes, std::size_t first, std::size_t last) {
  check_keyframes(boxes, first, last);
  const std::size_t n = last - first;
  for (std::size_t k = 1; k < n; ++k) boxes[first + k] = blend(boxes[first], boxes[last], k, n);
}

void track_between(std::vector<Box>& boxes, std::size_t first, std::size_t last,
                   const FrameSource& frames, const std::string& tracker) {
  check_keyframes(boxes, first, last);
  if (last - first < 2) return;
  std::array<std::vector<Box>, 2> runs{run(tracker, frames, boxes[first], first, last),
                                       run(tracker, frames, boxes[last], last, first)};
  std::reverse(runs[1].begin(), runs[1].end());
  const std::vector<Box> filled = smoothed_runs(boxes[first], boxes[last], runs);
  std::copy(filled.begin(), filled.end(), boxes.begin() + static_cast<std::ptrdiff_t>(first + 1));
}

}  // namespace rgbt::op
