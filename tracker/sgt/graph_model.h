// The joint model of eq. (5): patch weights s from a graph learned over the box's 64 patches and
// the background ring around them, solved by ADMM with a closed form for every subproblem, the
// modality weights r given (docs/sgt.md).
#pragma once

#include <Eigen/Core>
#include <array>

#include "tracker/sgt/sgt_params.h"

namespace rgbt::sgt {

inline constexpr int max_feature_rows = 32;  // d: 3 colour channels + gradient, 8 bins each
inline constexpr int max_admm_iterations = 16;

using Real = float;
using NodeMatrix = Eigen::Matrix<Real, node_count, node_count>;
using NodeVector = Eigen::Matrix<Real, node_count, 1>;
using NodeArray = Eigen::Array<Real, node_count, 1>;
// A modality's patch descriptors, one column per node (X^m, d × n).
using FeatureMatrix =
    Eigen::Matrix<Real, Eigen::Dynamic, node_count, Eigen::ColMajor, max_feature_rows, node_count>;

// X Xᵀ of a modality (d × d), the small system of the Woodbury identity.
using FeatureGram = Eigen::Matrix<Real, Eigen::Dynamic, Eigen::Dynamic, Eigen::ColMajor,
                                  max_feature_rows, max_feature_rows>;

// Euclidean projection of v onto the probability simplex with entry `excluded` held at 0 (a node
// is not its own neighbour): each column of the affinity A. For finite entries, exactly the result
// of sorting every entry and taking them largest first, bit for bit, in a fraction of the time.
NodeArray project_onto_simplex(const NodeArray& v, int excluded);

class GraphModel {
 public:
  explicit GraphModel(const SgtParams& params);

  // Solves eq. (5) for the given modalities' descriptors of the nodes (the box's patches and
  // the ring around it; columns scaled to unit length first) and seeds (1 in the shrunk box, 0
  // elsewhere), with each modality's fit weighted by r (ModalityWeights), a fixed number of
  // iterations, from a fresh start each time.
  void solve(int modalities, const std::array<FeatureMatrix, max_modalities>& descriptors,
             const NodeVector& seeds, const std::array<Real, max_modalities>& modality_weights);

  // The same solve in stages, for a frame loop that spreads it over several frames: start() sets
  // it up, each advance() runs up to `iterations` more and says whether the solve is done.
  void start(int modalities, const std::array<FeatureMatrix, max_modalities>& descriptors,
             const NodeVector& seeds, const std::array<Real, max_modalities>& modality_weights);
  bool advance(int iterations);
  bool solving() const { return done_ < iterations_; }

  const NodeVector& patch_weights() const { return s_; }  // s, before the sigmoid
  const NodeMatrix& affinity() const { return a_; }
  int iterations() const { return iterations_; }
  // Evaluating eq. (5) costs as much as an iteration, so it is done only when asked for.
  void record_objective(bool on) { record_objective_ = on; }
  // The objective after each iteration (when recorded), for tests and docs/sgt.md.
  const std::array<double, max_admm_iterations>& objective() const { return objective_; }

 private:
  void iterate(int it);
  void update_representation(int m, const FeatureMatrix& x);
  void update_noise(int m, const FeatureMatrix& x);
  void update_sparse_copy();
  void update_smooth_copy();
  void update_affinity(bool with_patch_weights);
  void update_patch_weights();
  double evaluate(const std::array<FeatureMatrix, max_modalities>& features) const;

  SgtParams params_;
  int modalities_ = 0;
  int iterations_ = 0;
  int done_ = 0;  // iterations of the current solve run so far
  bool record_objective_ = false;
  Real mu_ = 0;
  // Per modality: Z (representation), J (its l2,1 copy), K (its graph copy), their multipliers,
  // and E (noise).
  std::array<NodeMatrix, max_modalities> z_, j_, k_, y_sparse_, y_smooth_;
  std::array<FeatureMatrix, max_modalities> features_;  // X, unit columns, fixed during a solve
  std::array<FeatureMatrix, max_modalities> e_;
  // X Xᵀ: X is fixed during a solve, only the shift added to it changes.
  std::array<FeatureGram, max_modalities> feature_gram_;
  std::array<Real, max_modalities> r_{};
  NodeMatrix a_;
  NodeMatrix laplacian_;  // of A: Σ_ij A_ij ‖u_i − u_j‖² = tr(U L Uᵀ)
  NodeVector s_;
  NodeVector q_;
  std::array<double, max_admm_iterations> objective_{};
};

}  // namespace rgbt::sgt
