// ADMM for eq. (5): Z by the Woodbury identity, E and J by shrinkage, K by one Cholesky solve,
// A by simplex projection, s by one Cholesky solve (derivations in docs/sgt.md).
#include "tracker/sgt/graph_model.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <span>

namespace rgbt::sgt {
namespace {

constexpr Real tiny = 1e-6f;

// `entries` in descending order, each put at its rank: the number of entries above it, or equal to
// it and before it. The counts are branch-free and vectorise; the heap this replaces spent most
// of its time in comparisons that went either way.
void sort_descending(std::span<const Real> entries, std::span<Real> sorted) {
  const auto size = static_cast<int>(entries.size());
  for (int i = 0; i < size; ++i) {
    const Real value = entries[static_cast<std::size_t>(i)];
    int rank = 0;
    for (int j = 0; j < i; ++j) rank += entries[static_cast<std::size_t>(j)] >= value;
    for (int j = i; j < size; ++j) rank += entries[static_cast<std::size_t>(j)] > value;
    sorted[static_cast<std::size_t>(rank)] = value;
  }
}

// The simplex projection's threshold from `entries`: they are taken largest first until one
// cannot stay; then `next`, if given, is tried as the entry after them. False when `next` could
// stay as well: then more entries than these could.
bool simplex_threshold(std::span<const Real> entries, std::optional<Real> next, Real& threshold) {
  // Not zero-filled: each entry has a rank of its own, so every one read is written first. Ranks
  // would collide on NaN, which collect_above() never collects.
  std::array<Real, node_count> sorted;
  sort_descending(entries, sorted);
  const auto size = static_cast<int>(entries.size());
  Real cumulative = 0;
  threshold = 0;
  for (int k = 0; k < size || (k == size && next); ++k) {
    const Real largest = k < size ? sorted[static_cast<std::size_t>(k)] : *next;
    const Real candidate = (cumulative + largest - 1) / static_cast<Real>(k + 1);
    if (largest - candidate <= 0) return true;
    if (k == size) return false;
    cumulative += largest;
    threshold = candidate;
  }
  return true;
}

// The entries of v but `excluded` that are above `floor`, in order, in `entries[0, size)`, and
// the largest of the others, if any.
struct Collected {
  int size = 0;
  std::optional<Real> next;
};

Collected collect_above(const NodeArray& v, int excluded, Real floor,
                        std::array<Real, node_count>& entries) {
  int size = 0;
  bool below = false;
  Real next = 0;
  for (int i = 0; i < node_count; ++i) {
    if (i == excluded) continue;
    if (v(i) > floor) {
      entries[static_cast<std::size_t>(size++)] = v(i);
    } else if (!below || v(i) > next) {
      next = v(i);
      below = true;
    }
  }
  return {size, below ? std::optional<Real>(next) : std::nullopt};
}

// Σ_i ‖column_i‖: the l2,1 norm used for the noise E.
double column_norms(const FeatureMatrix& m) {
  double total = 0.0;
  for (int i = 0; i < m.cols(); ++i) total += m.col(i).norm();
  return total;
}

}  // namespace

// The threshold needs only the entries that stay positive. It never falls below the largest entry
// less 1, so only the entries above that are sorted, and the largest of the others is tried after
// them, as a sort of all would have offered it; should rounding keep that one too, all of them
// decide.
NodeArray project_onto_simplex(const NodeArray& v, int excluded) {
  Real largest = -std::numeric_limits<Real>::infinity();
  for (int i = 0; i < node_count; ++i) {
    if (i != excluded) largest = std::max(largest, v(i));
  }
  std::array<Real, node_count> entries;
  Collected collected = collect_above(v, excluded, largest - 1, entries);
  const auto taken = [&] {
    return std::span(entries).first(static_cast<std::size_t>(collected.size));
  };
  Real threshold = 0;
  if (!simplex_threshold(taken(), collected.next, threshold)) {
    collected = collect_above(v, excluded, -std::numeric_limits<Real>::infinity(), entries);
    simplex_threshold(taken(), collected.next, threshold);
  }
  NodeArray a = (v - threshold).max(Real{0});
  a(excluded) = 0;
  return a;
}

GraphModel::GraphModel(const SgtParams& params) : params_(params) {
  for (int m = 0; m < max_modalities; ++m) {
    e_[static_cast<std::size_t>(m)].resize(max_feature_rows, node_count);
  }
}

void GraphModel::solve(int modalities, const std::array<FeatureMatrix, max_modalities>& descriptors,
                       const NodeVector& seeds,
                       const std::array<Real, max_modalities>& modality_weights) {
  start(modalities, descriptors, seeds, modality_weights);
  advance(iterations_);
}

void GraphModel::start(int modalities, const std::array<FeatureMatrix, max_modalities>& descriptors,
                       const NodeVector& seeds,
                       const std::array<Real, max_modalities>& modality_weights) {
  // Unit columns: a patch is represented by its pattern, not its gradient mass, and the
  // modalities' residuals are comparable.
  for (int m = 0; m < modalities; ++m) {
    const auto i = static_cast<std::size_t>(m);
    features_[i] = descriptors[i];
    for (int col = 0; col < node_count; ++col) {
      const Real norm = features_[i].col(col).norm();
      if (norm > tiny) features_[i].col(col) /= norm;
    }
    feature_gram_[i].noalias() = features_[i] * features_[i].transpose();
  }
  modalities_ = modalities;
  iterations_ = std::min(params_.admm_iterations, max_admm_iterations);
  done_ = 0;
  q_ = seeds;
  s_ = seeds;
  mu_ = static_cast<Real>(params_.admm_mu);
  a_.setConstant(1.0f / (node_count - 1));
  a_.diagonal().setZero();
  laplacian_ = -(a_ + a_.transpose());
  laplacian_.diagonal() = a_.rowwise().sum().array() + 1.0f;
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    z_[i].setZero();
    j_[i].setZero();
    k_[i].setZero();
    y_sparse_[i].setZero();
    y_smooth_[i].setZero();
    e_[i].setZero(features_[i].rows(), node_count);
    r_[i] = std::max(tiny, modality_weights[i]);
  }
  objective_.fill(0.0);
}

bool GraphModel::advance(int iterations) {
  for (int k = 0; k < iterations && done_ < iterations_; ++k, ++done_) iterate(done_);
  return done_ == iterations_;
}

void GraphModel::iterate(int it) {
  for (int m = 0; m < modalities_; ++m) {
    update_representation(m, features_[static_cast<std::size_t>(m)]);
    update_noise(m, features_[static_cast<std::size_t>(m)]);
  }
  update_sparse_copy();
  update_smooth_copy();
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    y_sparse_[i] += mu_ * (z_[i] - j_[i]);
    y_smooth_[i] += mu_ * (z_[i] - k_[i]);
  }
  // The first affinity comes from the representations alone: s still equals q then, and
  // α(q_i − q_j)² would cut every edge between the seeds' classes, so that s = q stayed the
  // fixed point whatever the patches look like.
  update_affinity(it > 0);
  update_patch_weights();
  if (record_objective_) objective_[static_cast<std::size_t>(it)] = evaluate(features_);
  mu_ = std::min(static_cast<Real>(params_.admm_mu_max), mu_ * static_cast<Real>(params_.admm_rho));
}

// (r² XᵀX + 2μ I) Z = r² Xᵀ(X − E) + μ(J + K) − Y_J − Y_K, inverted through the d × d system of
// the Woodbury identity because d ≤ 32 < n = 64.
void GraphModel::update_representation(int m, const FeatureMatrix& x) {
  const auto i = static_cast<std::size_t>(m);
  const Real r2 = std::max(tiny, r_[i] * r_[i]);
  const Real c = 2 * mu_;
  NodeMatrix rhs = r2 * (x.transpose() * (x - e_[i]));
  rhs += mu_ * (j_[i] + k_[i]) - y_sparse_[i] - y_smooth_[i];
  FeatureGram inner = feature_gram_[i];
  inner.diagonal().array() += c / r2;
  const Eigen::LLT<FeatureGram> cholesky(inner);
  const FeatureMatrix projected = x * rhs;
  const FeatureMatrix solved = cholesky.solve(projected);
  z_[i].noalias() = (rhs - x.transpose() * solved) / c;
}

// Column-wise shrinkage: E_i = max(0, 1 − (λ/r²)/‖G_i‖) G_i with G = X − XZ.
void GraphModel::update_noise(int m, const FeatureMatrix& x) {
  const auto i = static_cast<std::size_t>(m);
  const Real threshold = static_cast<Real>(params_.lambda) / std::max(tiny, r_[i] * r_[i]);
  e_[i].noalias() = x - x * z_[i];
  for (int col = 0; col < node_count; ++col) {
    const Real norm = e_[i].col(col).norm();
    e_[i].col(col) *= norm > threshold ? 1 - threshold / norm : 0;
  }
}

// Group shrinkage of Z + Y_J/μ: each coefficient (j, i) is kept or dropped in all modalities at
// once, which is what makes the representation joint. Whole-matrix expressions, vectorised: each
// entry's sum of squares still adds the modalities in order, as one coefficient at a time would.
void GraphModel::update_sparse_copy() {
  const Real threshold = static_cast<Real>(params_.gamma) / mu_;
  NodeMatrix norm = NodeMatrix::Zero();
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    j_[i] = z_[i] + y_sparse_[i] / mu_;
    norm.array() += j_[i].array().square();
  }
  // std::sqrt, which the compiler vectorises correctly rounded: Eigen's fast-math square root of
  // a packet is an approximation, and not that of one coefficient at a time.
  std::transform(norm.data(), norm.data() + norm.size(), norm.data(),
                 [](Real v) { return std::sqrt(v); });
  NodeMatrix keep = (norm.array() > threshold).select(Real{1} - threshold / norm.array(), Real{0});
  // A patch is represented by the others (diag Z = 0): else Z = I fits every patch exactly,
  // all representations are equally far apart and the affinity says nothing.
  keep.diagonal().setZero();
  for (int m = 0; m < modalities_; ++m) j_[static_cast<std::size_t>(m)].array() *= keep.array();
}

// K (2δL + μI) = μZ + Y_K: one Cholesky of an n × n matrix shared by the modalities.
void GraphModel::update_smooth_copy() {
  NodeMatrix system = static_cast<Real>(2 * params_.delta) * laplacian_;
  system.diagonal().array() += mu_;
  const Eigen::LLT<NodeMatrix> cholesky(system);
  // The modalities' right-hand sides side by side: one solve with all of them costs less than one
  // per modality.
  Eigen::Matrix<Real, node_count, max_modalities * node_count> rhs;
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    rhs.middleCols<node_count>(m * node_count) = (mu_ * z_[i] + y_smooth_[i]).transpose();
  }
  auto stacked = rhs.leftCols(modalities_ * node_count);
  cholesky.solveInPlace(stacked);
  for (int m = 0; m < modalities_; ++m) {
    k_[static_cast<std::size_t>(m)] = rhs.middleCols<node_count>(m * node_count).transpose();
  }
}

// Each column of A minimises Σ_i A_ij (δ‖Z_i − Z_j‖² + α(s_i − s_j)²) + ω/2 ‖A_j‖² on the simplex,
// without self-loops.
void GraphModel::update_affinity(bool with_patch_weights) {
  // Σ_m Z_mᵀ Z_m is symmetric: its lower triangle is computed, for half the products, then
  // mirrored so that each column's distances are one vector expression.
  NodeMatrix gram = NodeMatrix::Zero();
  for (int m = 0; m < modalities_; ++m) {
    gram.selfadjointView<Eigen::Lower>().rankUpdate(z_[static_cast<std::size_t>(m)].transpose());
  }
  gram.triangularView<Eigen::StrictlyUpper>() = gram.transpose();
  const NodeArray norms = gram.diagonal().array();
  const Real delta = static_cast<Real>(params_.delta);
  const Real alpha = with_patch_weights ? static_cast<Real>(params_.alpha) : Real{0};
  const Real omega = static_cast<Real>(params_.omega);
  for (int col = 0; col < node_count; ++col) {
    const NodeArray distance = (norms + norms(col) - 2 * gram.col(col).array()).max(Real{0});
    NodeArray v = -(delta * distance + alpha * (s_.array() - s_(col)).square()) / omega;
    a_.col(col) = project_onto_simplex(v, col);
  }
  // Columns sum to 1, so diag(Aᵀ1) = I.
  laplacian_ = -(a_ + a_.transpose());
  laplacian_.diagonal() = a_.rowwise().sum().array() + 1.0f;
}

// (αL + βI) s = βq.
void GraphModel::update_patch_weights() {
  NodeMatrix system = static_cast<Real>(params_.alpha) * laplacian_;
  system.diagonal().array() += static_cast<Real>(params_.beta);
  const NodeVector rhs = static_cast<Real>(params_.beta) * q_;
  s_ = Eigen::LLT<NodeMatrix>(system).solve(rhs);
}

double GraphModel::evaluate(const std::array<FeatureMatrix, max_modalities>& features) const {
  double value = 0.0;
  for (int m = 0; m < modalities_; ++m) {
    const auto i = static_cast<std::size_t>(m);
    const FeatureMatrix residual = features[i] - features[i] * z_[i] - e_[i];
    value += 0.5 * r_[i] * r_[i] * residual.squaredNorm() + params_.lambda * column_norms(e_[i]) +
             params_.delta * (z_[i] * laplacian_ * z_[i].transpose()).trace();
  }
  double sparse = 0.0;
  for (int col = 0; col < node_count; ++col) {
    for (int row = 0; row < node_count; ++row) {
      double norm2 = 0.0;
      for (int m = 0; m < modalities_; ++m) {
        norm2 +=
            z_[static_cast<std::size_t>(m)](row, col) * z_[static_cast<std::size_t>(m)](row, col);
      }
      sparse += std::sqrt(norm2);
    }
  }
  value += params_.gamma * sparse;
  value += params_.alpha * s_.dot(laplacian_ * s_) + params_.beta * (s_ - q_).squaredNorm();
  value += 0.5 * params_.omega * a_.squaredNorm();
  return value;
}

}  // namespace rgbt::sgt
