// The rig's one frame pairer. The cameras run free, so the frames that belong together can arrive
// a period apart: a cycle pairs the closest in time among the newest two frames of each camera,
// and never pairs a CCD frame a second time.
#pragma once

#include <cstdint>
#include <cstdlib>

namespace rgbt::rig {

// A camera's newest two frames, either null until it has them. `Frame` has `timestamp_ns` and
// `sequence`.
template <typename Frame>
struct NewestTwo {
  const Frame* newest = nullptr;
  const Frame* previous = nullptr;
};

template <typename Frame>
struct FramePair {
  const Frame* visible = nullptr;
  const Frame* infrared = nullptr;
};

// The pair closest in time; the two newest when either camera has nothing yet. A CCD frame whose
// sequence is `paired_ccd` was paired last cycle and is not offered again.
template <typename Frame>
FramePair<Frame> closest_pair(NewestTwo<Frame> ccd, NewestTwo<Frame> thermal,
                              std::uint64_t paired_ccd) {
  FramePair<Frame> best{ccd.newest, thermal.newest};
  if (ccd.newest == nullptr || thermal.newest == nullptr) return best;
  const auto apart = [](const FramePair<Frame>& p) {
    return std::abs(p.visible->timestamp_ns - p.infrared->timestamp_ns);
  };
  for (const FramePair<Frame> candidate : {FramePair<Frame>{ccd.newest, thermal.previous},
                                           FramePair<Frame>{ccd.previous, thermal.newest},
                                           FramePair<Frame>{ccd.previous, thermal.previous}}) {
    if (candidate.visible == nullptr || candidate.infrared == nullptr) continue;
    if (candidate.visible == ccd.previous && ccd.previous->sequence == paired_ccd) continue;
    if (apart(candidate) < apart(best)) best = candidate;
  }
  return best;
}

}  // namespace rgbt::rig
