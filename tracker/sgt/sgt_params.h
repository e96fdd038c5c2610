// SGT's parameters (the paper's § Parameter Settings) and the capacities its storage is sized from.
#pragma once

#include "tracker/track_state.h"

namespace rgbt::sgt {

inline constexpr int patches_per_side = 8;
inline constexpr int patch_count = patches_per_side * patches_per_side;  // the box's patches
// The graph's nodes: the box's patches and one ring of background patches around the box.
inline constexpr int surround_per_side = patches_per_side + 2;
inline constexpr int node_count = surround_per_side * surround_per_side;
inline constexpr int bins = 8;            // per colour channel and for gradient orientation
inline constexpr int max_modalities = 2;  // visible and infrared

// Every buffer is sized from these at construction; update() never grows anything.
struct SgtCapacity {
  int region_side = 320;      // largest resampled search region, pixels per side
  int support_vectors = 100;  // the structured SVM's budget
  int training_samples = 81;  // boxes sampled around the target to train on each frame
  int candidates = 400;       // translation candidates scored per frame (all levels)
};

// The scale filter's parameters are those of the discriminative scale space tracker (Danelljan
// et al., BMVC 2014), which introduced this filter: 33 sizes 2% apart, learning rate 0.025,
// regulariser 0.01, a label of σ = ¼ √33 sizes, each size resampled to at most 512 pixels.
struct ScaleFilterParams {
  int scales = 33;
  double step = 1.02;
  double learning_rate = 0.025;
  double lambda = 0.01;
  double sigma_factor = 0.25;
  int template_area = 512;
};

struct SgtParams {
  // The frame is scaled so the box's shorter side is this long…
  double box_short_side = 32.0;
  // …unless its longer side would exceed this (it bounds the region, hence the work).
  double box_long_side_max = 128.0;

  // Eq. (5): graph learning.
  double lambda = 0.1;  // noise E, l2,1
  double gamma = 0.1;   // representation Z, l2,1 across modalities
  double delta = 11.0;  // graph smoothness of Z over the affinity A
  double omega = 1.0;   // ‖A‖² regulariser
  double alpha = 10.0;  // smoothness of the patch weights s over A
  double beta = 0.15;   // fit of s to the seeds q
  double sigma = 37.0;  // ŝ = 1 / (1 + exp(−σ s))
  // The seed q of the box's outer ring of patches, between the shrunk box (1) and the background
  // ring outside the box (0): undecided, so that a cluster of ring patches the graph links to
  // neither is not taken for background (docs/sgt.md).
  double box_ring_seed = 0.5;
  int admm_iterations = 6;
  // After the first frame a solve runs this many iterations a frame, from the frame after the
  // learning frame that started it: 3 spreads it over two frames. Run whole on the next frame (6),
  // the rig loop's compute p99 was 12.4 ms on the simulated rig (60 s at 640×480, virtual clock),
  // over the 10 ms the loop allows; with 3 it is 9.6 ms (docs/sgt.md).
  int admm_iterations_per_frame = 3;
  double admm_mu = 0.5;   // initial ADMM penalty
  double admm_rho = 1.5;  // penalty growth per iteration
  double admm_mu_max = 1e4;

  // Loss awareness (docs/sgt.md, "Confidence, states and re-detection"). The kept appearance
  // follows the trusted frames at this rate per frame (a memory of about 50 frames, two seconds
  // at 25 Hz)…
  double keep_rate = 0.02;
  // …and what is usual for the box's agreement with it and for how far it stands out, against
  // which each frame is judged: the mean over the first frames after the given box (a third of a
  // second at 30 Hz), then followed at this rate on each trusted frame.
  int usual_frames = 10;
  double usual_agreement_rate = 0.05;
  // Doubt below 0.2, lost below 0.1, trusted from 0.3: chosen on the shared sequences and the
  // simulated rig's scenes (in-sample), where 95% of the frames with the box on the target stay
  // tracking with them. A lost target is taken back from 0.7: the frames with the box off the
  // target there reach 0.71 once and 0.61 twice; at 0.3 dtb70_surfing06's box was taken back off
  // the surfer, at 0.8 otb_human3's walker, found again at 0.59–0.79, waited 32 frames
  // (in-sample, docs/sgt.md).
  TrackStateRule state_rule{0.2, 0.1, 0.3, 0.7};
  // A band whose box stands out at half its usual separability or more sees the box: the least
  // agreement among such bands is the box's, so that a band that sees something else (the CCD on
  // a warm window the thermal band takes for the walker) is not outvoted.
  double band_sees_box = 0.5;
  // A tracked frame moves the kept appearance only at this confidence or above, and only after
  // this many tracked in a row (a third of a second at 30 Hz): taken in at once, a window on the
  // simulated leaves scene became the target within 12 frames.
  double keep_confidence = 0.5;
  int keep_after_frames = 10;
  // Lost, every other frame searches one tile of the frame instead of the last position, the
  // tiles in rings round where the target was lost, so a frame's work stays a search's; a box
  // found there is taken only at the state rule's reacquire line or above.
  bool redetect = true;

  // Eqs. (7)-(8): structured SVM.
  double nu = 0.67;             // weight of h_{t-1} against h_0
  double theta = 0.0;           // update only above this confidence
  double svm_c = 100.0;         // Struck's slack bound
  int svm_optimise_steps = 10;  // SMO steps over old patterns per update
  double sample_radius = 0.75;  // training samples reach this × the shorter scaled side

  // The search is centred this share of the box's last displacement ahead of it; 0 centres it on
  // the last position, as the paper does. A target that moves by more than the window's half
  // side between frames is otherwise lost (uav_wakeboard3 at frame 52); the whole displacement
  // (1) overshoots a target that turns. 0.5 from the tuning set's sweep (docs/sgt.md).
  double motion_prediction = 0.5;

  // Scale: the box's size from the discriminative scale filter (scale_filter.h), learned on the
  // learning frames. Off, from the paper's pyramid below, scored by the SVM (docs/sgt.md).
  bool discriminative_scale = true;
  // The filter's size is taken only where the SVM scores it at least as well as the current one.
  // Without that consent the filter alone shrank the box of a rendered striped target that keeps
  // its size to 0.25× in 29 frames (sgt_core_test.cpp; docs/sgt.md, "Scale").
  bool scale_needs_consent = true;
  ScaleFilterParams scale_filter;
  // The paper's pyramid: N scales a^n around the new centre.
  int scales = 5;
  double scale_step = 1.03;
  // What a^n gives up in score per step |n|: the size changes slowly. Without it a partly
  // occluded target's box shrinks away from the occluder frame after frame and learns the part.
  double scale_change_cost = 0.02;

  // Modality weights: the mean squared distance between a clean band's unit patch histograms
  // and its learned appearance of the target from one learning frame to the next; below it, a
  // band's residual is noise and does not lower its weight.
  double clean_residual = 0.05;
  // Learning frames over which each band's usual residual is measured, then fixed (Γ).
  int reliability_frames = 3;

  // A modality whose region has less grey-level spread than this (standard deviation) is
  // treated as blind: a covered lens, a flat-field pause, a saturated sensor.
  double blind_contrast = 4.0;
  // A band that cannot tell the box from what surrounds it gives nothing to track: its weight is
  // scaled down in proportion as the squared distance between the mean unit patch histograms of
  // the shrunk box and of the background ring around the box (0 … 2) falls below this. A region
  // of uniform noise measures at most 0.04 in either band; 0.1 is two and a half times that
  // (docs/sgt.md, "The separability guard").
  double separable_distance = 0.1;

  // The learned parts, each of which can be switched off to measure what it does (ablations):
  // off, ŝ is the seeds q, r^m is 1, and the SVM and weights learn on every frame.
  bool learned_patch_weights = true;
  bool learned_modality_weights = true;
  bool confidence_gate = true;

  // Known constant offset of the infrared image against the visible one (pixels, RGB frame).
  double infrared_dx = 0.0;
  double infrared_dy = 0.0;
};

}  // namespace rgbt::sgt
