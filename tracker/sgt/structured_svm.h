// The structured SVM of eqs. (7)-(8), Struck-style: linear kernel, loss 1 − IoU, SMO steps, and a
// support-vector budget fixed at construction.
#pragma once

#include <vector>

#include "tracker/sgt/sgt_params.h"

namespace rgbt::sgt {

// a·b for each of `count` vectors b, `dimensions` floats apart from `first`, into out: every sum
// taken in the order of one plain loop over the dimensions, so bit for bit that loop's, but four
// at a time, so that each addition does not wait for the one before it.
void dot_each(const float* a, const float* first, int dimensions, int count, float* out);

class StructuredSvm {
 public:
  StructuredSvm(int dimensions, const SgtCapacity& capacity, const SgtParams& params);

  // Forgets everything learned (a re-initialisation).
  void reset();

  // One frame's structured sample: `samples` holds `count` descriptors of `dimensions` floats,
  // the first being the tracked box; `losses[k]` = 1 − IoU(sample k, tracked box).
  void update(const float* samples, const float* losses, int count);

  // After the first frame's update: h_0 of eq. (7) is frozen from here on.
  void freeze_initial();

  // ν h_{t−1} + (1 − ν) h_0: Ψ's score is its dot product with this.
  const float* classifier() const { return combined_.data(); }

  // Ψ's score as a fraction of the positive support vectors' mean score: about 1 for a box like
  // the target the model learned, about 0 or below for one like any other (0 with no model).
  float confidence(const float* psi) const;

  int support_vectors() const { return count_; }
  int budget() const { return budget_; }

 private:
  int add_support_vector(const float* psi, float loss, int pattern, bool positive);
  void remove_support_vector(int k);
  void smo_step(int plus, int minus);
  void optimise_pattern(int pattern);
  void enforce_budget();
  void drop_zero_vectors();
  void refresh_combined();
  float dot(const float* a, const float* b) const;
  float* vector_of(int k) { return &vectors_[static_cast<std::size_t>(k) * dimensions_]; }
  const float* vector_of(int k) const {
    return &vectors_[static_cast<std::size_t>(k) * dimensions_];
  }
  float& gram(int a, int b) { return gram_[static_cast<std::size_t>(a * slots_ + b)]; }

  int dimensions_;
  int budget_;
  int slots_;  // the budget plus the two vectors an update may add before trimming
  float c_;
  float nu_;
  int optimise_steps_;
  int count_ = 0;
  int next_pattern_ = 0;
  int round_robin_ = 0;
  bool frozen_ = false;
  float positive_score_ = 0.0f;  // the positive support vectors' mean score
  std::vector<float> vectors_;   // slots × dimensions
  std::vector<float> gram_;      // slots × slots kernel cache
  std::vector<float> beta_;
  std::vector<float> gradient_;  // −loss − wᵀΦ
  std::vector<float> loss_;
  std::vector<int> pattern_;
  std::vector<char> positive_;
  std::vector<float> w_;                // h_{t−1}
  std::vector<float> initial_;          // h_0
  std::vector<float> combined_;         // ν h_{t−1} + (1 − ν) h_0
  std::vector<float> sample_gradient_;  // per training sample of the current frame
};

}  // namespace rgbt::sgt
