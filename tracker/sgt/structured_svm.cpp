// Budgeted linear Struck: new patterns enter with their worst violator, old ones are re-optimised
// round-robin, and the budget drops the negative vector whose removal moves w the least.
#include "tracker/sgt/structured_svm.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rgbt::sgt {
namespace {

constexpr float zero_beta = 1e-8f;

float plain_dot(const float* a, const float* b, int dimensions) {
  float sum = 0.0f;
  for (int d = 0; d < dimensions; ++d) sum += a[d] * b[d];
  return sum;
}

}  // namespace

void dot_each(const float* a, const float* first, int dimensions, int count, float* out) {
  const auto stride = static_cast<std::size_t>(dimensions);
  int k = 0;
  for (; k + 4 <= count; k += 4) {
    const float* b0 = first + static_cast<std::size_t>(k) * stride;
    const float* b1 = b0 + stride;
    const float* b2 = b1 + stride;
    const float* b3 = b2 + stride;
    float s0 = 0.0f;
    float s1 = 0.0f;
    float s2 = 0.0f;
    float s3 = 0.0f;
    for (int d = 0; d < dimensions; ++d) {
      s0 += a[d] * b0[d];
      s1 += a[d] * b1[d];
      s2 += a[d] * b2[d];
      s3 += a[d] * b3[d];
    }
    out[k] = s0;
    out[k + 1] = s1;
    out[k + 2] = s2;
    out[k + 3] = s3;
  }
  for (; k < count; ++k)
    out[k] = plain_dot(a, first + static_cast<std::size_t>(k) * stride, dimensions);
}

StructuredSvm::StructuredSvm(int dimensions, const SgtCapacity& capacity, const SgtParams& params)
    : dimensions_(dimensions),
      budget_(capacity.support_vectors),
      slots_(capacity.support_vectors + 2),
      c_(static_cast<float>(params.svm_c)),
      nu_(static_cast<float>(params.nu)),
      optimise_steps_(params.svm_optimise_steps),
      vectors_(static_cast<std::size_t>(slots_) * dimensions),
      gram_(static_cast<std::size_t>(slots_) * slots_),
      beta_(static_cast<std::size_t>(slots_)),
      gradient_(static_cast<std::size_t>(slots_)),
      loss_(static_cast<std::size_t>(slots_)),
      pattern_(static_cast<std::size_t>(slots_)),
      positive_(static_cast<std::size_t>(slots_)),
      w_(static_cast<std::size_t>(dimensions)),
      initial_(static_cast<std::size_t>(dimensions)),
      combined_(static_cast<std::size_t>(dimensions)),
      sample_gradient_(static_cast<std::size_t>(capacity.training_samples)) {}

void StructuredSvm::reset() {
  count_ = 0;
  next_pattern_ = 0;
  round_robin_ = 0;
  frozen_ = false;
  std::fill(w_.begin(), w_.end(), 0.0f);
  refresh_combined();
}

float StructuredSvm::dot(const float* a, const float* b) const {
  return plain_dot(a, b, dimensions_);
}

void StructuredSvm::update(const float* samples, const float* losses, int count) {
  count = std::min(count, static_cast<int>(sample_gradient_.size()));
  // The most violated box of the new frame: the smallest −loss − wᵀΦ.
  dot_each(w_.data(), samples, dimensions_, count, sample_gradient_.data());
  int worst = 0;
  for (int k = 0; k < count; ++k) {
    sample_gradient_[static_cast<std::size_t>(k)] =
        -losses[k] - sample_gradient_[static_cast<std::size_t>(k)];
    if (sample_gradient_[static_cast<std::size_t>(k)] <
        sample_gradient_[static_cast<std::size_t>(worst)]) {
      worst = k;
    }
  }
  const int pattern = next_pattern_++;
  const int plus = add_support_vector(samples, 0.0f, pattern, true);
  if (worst != 0) {
    const int minus = add_support_vector(samples + static_cast<std::size_t>(worst) * dimensions_,
                                         losses[worst], pattern, false);
    smo_step(plus, minus);
  }
  for (int step = 0; step < optimise_steps_ && count_ > 0; ++step) {
    optimise_pattern(pattern_[static_cast<std::size_t>(round_robin_++ % count_)]);
  }
  drop_zero_vectors();
  enforce_budget();
  refresh_combined();
}

int StructuredSvm::add_support_vector(const float* psi, float loss, int pattern, bool positive) {
  const int k = count_++;
  std::copy_n(psi, dimensions_, vector_of(k));
  dot_each(vector_of(k), vector_of(0), dimensions_, k + 1, &gram(k, 0));
  for (int other = 0; other < k; ++other) gram(other, k) = gram(k, other);
  const auto i = static_cast<std::size_t>(k);
  beta_[i] = 0.0f;
  loss_[i] = loss;
  pattern_[i] = pattern;
  positive_[i] = positive ? 1 : 0;
  gradient_[i] = -loss - dot(w_.data(), vector_of(k));
  return k;
}

// Moves λ of β from `minus` to `plus` (same pattern): the exact line minimum, clipped so that
// β_plus stays at most C for the pattern's true box and at most 0 for any other.
void StructuredSvm::smo_step(int plus, int minus) {
  if (plus == minus) return;
  const auto p = static_cast<std::size_t>(plus);
  const auto m = static_cast<std::size_t>(minus);
  const float curvature = gram(plus, plus) + gram(minus, minus) - 2.0f * gram(plus, minus);
  if (curvature <= 0.0f) return;
  const float bound = (positive_[p] ? c_ : 0.0f) - beta_[p];
  const float lambda = std::clamp((gradient_[p] - gradient_[m]) / curvature, 0.0f, bound);
  if (lambda <= 0.0f) return;
  beta_[p] += lambda;
  beta_[m] -= lambda;
  const float* vp = vector_of(plus);
  const float* vm = vector_of(minus);
  for (int d = 0; d < dimensions_; ++d) w_[static_cast<std::size_t>(d)] += lambda * (vp[d] - vm[d]);
  for (int k = 0; k < count_; ++k) {
    gradient_[static_cast<std::size_t>(k)] -= lambda * (gram(k, plus) - gram(k, minus));
  }
}

void StructuredSvm::optimise_pattern(int pattern) {
  int plus = -1;
  int minus = -1;
  for (int k = 0; k < count_; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (pattern_[i] != pattern) continue;
    const bool can_grow = beta_[i] < (positive_[i] ? c_ : 0.0f);
    if (can_grow && (plus < 0 || gradient_[i] > gradient_[static_cast<std::size_t>(plus)]))
      plus = k;
    if (minus < 0 || gradient_[i] < gradient_[static_cast<std::size_t>(minus)]) minus = k;
  }
  if (plus >= 0 && minus >= 0) smo_step(plus, minus);
}

void StructuredSvm::remove_support_vector(int k) {
  const int last = --count_;
  if (k != last) {
    std::copy_n(vector_of(last), dimensions_, vector_of(k));
    for (int other = 0; other <= last; ++other) {
      gram(k, other) = gram(last, other);
      gram(other, k) = gram(other, last);
    }
    gram(k, k) = gram(last, last);
    const auto to = static_cast<std::size_t>(k);
    const auto from = static_cast<std::size_t>(last);
    beta_[to] = beta_[from];
    gradient_[to] = gradient_[from];
    loss_[to] = loss_[from];
    pattern_[to] = pattern_[from];
    positive_[to] = positive_[from];
  }
}

// A vector with β = 0 adds nothing to w; a pattern's true box goes only with its last negative.
void StructuredSvm::drop_zero_vectors() {
  for (int k = count_ - 1; k >= 0; --k) {
    const auto i = static_cast<std::size_t>(k);
    if (std::abs(beta_[i]) > zero_beta) continue;
    const bool alone = std::count(pattern_.begin(), pattern_.begin() + count_, pattern_[i]) == 1;
    if (!positive_[i] || alone) remove_support_vector(k);
  }
}

// Struck's budget rule: remove the negative vector r whose β, moved onto its pattern's true box
// p, changes w least: ‖Δw‖² = β_r² (K_rr + K_pp − 2 K_rp).
void StructuredSvm::enforce_budget() {
  while (count_ > budget_) {
    int remove = -1;
    int onto = -1;
    float best = std::numeric_limits<float>::max();
    for (int k = 0; k < count_; ++k) {
      if (positive_[static_cast<std::size_t>(k)]) continue;
      for (int p = 0; p < count_; ++p) {
        if (!positive_[static_cast<std::size_t>(p)] ||
            pattern_[static_cast<std::size_t>(p)] != pattern_[static_cast<std::size_t>(k)]) {
          continue;
        }
        const float b = beta_[static_cast<std::size_t>(k)];
        const float change = b * b * (gram(k, k) + gram(p, p) - 2.0f * gram(k, p));
        if (change < best) {
          best = change;
          remove = k;
          onto = p;
        }
      }
    }
    if (remove < 0) break;
    const float b = beta_[static_cast<std::size_t>(remove)];
    const float* vr = vector_of(remove);
    const float* vp = vector_of(onto);
    for (int d = 0; d < dimensions_; ++d) w_[static_cast<std::size_t>(d)] += b * (vp[d] - vr[d]);
    for (int k = 0; k < count_; ++k) {
      gradient_[static_cast<std::size_t>(k)] -= b * (gram(k, onto) - gram(k, remove));
    }
    beta_[static_cast<std::size_t>(onto)] += b;
    remove_support_vector(remove);
    drop_zero_vectors();
  }
}

void StructuredSvm::freeze_initial() {
  initial_ = w_;
  frozen_ = true;
  refresh_combined();
}

void StructuredSvm::refresh_combined() {
  const std::vector<float>& h0 = frozen_ ? initial_ : w_;
  for (std::size_t d = 0; d < combined_.size(); ++d)
    combined_[d] = nu_ * w_[d] + (1.0f - nu_) * h0[d];
  float sum = 0.0f;
  int positives = 0;
  for (int k = 0; k < count_; ++k) {
    if (!positive_[static_cast<std::size_t>(k)] || beta_[static_cast<std::size_t>(k)] <= 0.0f)
      continue;
    sum += dot(vector_of(k), combined_.data());
    ++positives;
  }
  positive_score_ = positives > 0 ? sum / static_cast<float>(positives) : 0.0f;
}

// Every Ψ holds non-negative histograms, so the cosine of two unrelated boxes is far from 0 (0.47
// to 0.95 on real sequences, lost frames included) and a threshold on it never closes. The score
// has a zero: the classifier's β sum to 0 over each frame's sample, which cancels what all boxes
// share, and only what tells the target from its surround is left.
float StructuredSvm::confidence(const float* psi) const {
  return positive_score_ > 0.0f ? dot(combined_.data(), psi) / positive_score_ : 0.0f;
}

}  // namespace rgbt::sgt
