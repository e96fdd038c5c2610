// The occlusion and exit cuts of a short-term sequence, band by band.
#include "eval/long_term_cut.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/core.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "base/image_folder.h"
#include "eval/box_file.h"
#include "eval/sequence_images.h"
#include "tracker/box.h"

namespace rgbt::eval {
namespace fs = std::filesystem;
namespace {

// The bands as the RGBT234 layout names them.
struct BandLayout {
  const char* folder;
  const char* suffix;
  const char* truth;
};
constexpr std::array<BandLayout, 2> bands = {BandLayout{"visible", "v", "visible.txt"},
                                             BandLayout{"infrared", "i", "infrared.txt"}};

constexpr double cover_margin = 0.25;  // the occluder is the box grown by this share each side
constexpr double in_view = 0.25;       // a target with less of its area in view is absent
// The exit's view is this share of the frame each way: a target up to a fifth of the frame wide,
// in its middle, can leave it.
constexpr double view_share = 0.4;

// The source's truth per band: empty for a band the sequence does not have.
std::array<std::vector<Box>, 2> truth_of(const fs::path& source, const SequenceFiles& files) {
  std::array<std::vector<Box>, 2> truth;
  const std::array<bool, 2> present = {!files.visible.empty(), !files.infrared.empty()};
  for (std::size_t b = 0; b < bands.size(); ++b) {
    if (!present[b]) continue;
    truth[b] = read_truth_boxes(source / bands[b].truth);
    if (truth[b].size() < files.frames())
      throw std::invalid_argument(source.string() + ": " + bands[b].truth + " has " +
                                  std::to_string(truth[b].size()) + " boxes for " +
                                  std::to_string(files.frames()) + " frames");
  }
  return truth;
}

// The box the cut follows on frame f: the visible band's, else the thermal one's.
std::optional<Box> reference(const std::array<std::vector<Box>, 2>& truth, std::size_t f) {
  for (const auto& band : truth)
    if (!band.empty() && is_valid(band[f])) return band[f];
  return std::nullopt;
}

cv::Rect pixels_of(const Box& box) {
  return {static_cast<int>(std::lround(box.x - 1.0)), static_cast<int>(std::lround(box.y - 1.0)),
          static_cast<int>(std::lround(box.w)), static_cast<int>(std::lround(box.h))};
}

// Covers the target with the background beside it, in every band: the box grown by a quarter
// each side, filled from as far to its right, left, below or above, the first that is whole in
// the frame.
void cover(const Box& target, const cv::Size& frame, std::array<cv::Mat*, 2> images,
           const fs::path& source, std::size_t f) {
  const double gw = target.w * cover_margin;
  const double gh = target.h * cover_margin;
  const cv::Rect hidden =
      pixels_of({target.x - gw, target.y - gh, target.w + 2 * gw, target.h + 2 * gh}) &
      cv::Rect({0, 0}, frame);
  const std::array<cv::Point, 4> shifts = {cv::Point{hidden.width, 0}, cv::Point{-hidden.width, 0},
                                           cv::Point{0, hidden.height},
                                           cv::Point{0, -hidden.height}};
  for (const cv::Point& shift : shifts) {
    const cv::Rect patch = hidden + shift;
    if ((patch & cv::Rect({0, 0}, frame)) != patch) continue;
    for (cv::Mat* image : images)
      if (image != nullptr && !image->empty()) (*image)(patch).copyTo((*image)(hidden));
    return;
  }
  throw std::invalid_argument(source.string() + ": no background beside the target at frame " +
                              std::to_string(f + 1));
}

// How far into its pan away the view is on frame f: 0 following the target, 1 away from it.
double pan_share(int f, const LongTermCut& cut) {
  if (f < cut.first - pan_frames || f >= cut.first + cut.frames + pan_frames) return 0.0;
  if (f < cut.first) return static_cast<double>(f - cut.first + pan_frames + 1) / (pan_frames + 1);
  if (f < cut.first + cut.frames) return 1.0;
  return static_cast<double>(cut.first + cut.frames + pan_frames - f) / (pan_frames + 1);
}

// The view (`view_share` of the frame) for frame f: centred on the target (inside the frame), moved
// `share` of the way to where the target is just out of it on side `side` (0 right, 1 left,
// 2 down, 3 up: the way the view moves).
cv::Rect view_of(const Box& target, const cv::Size& frame, int side, double share) {
  const cv::Size view(static_cast<int>(frame.width * view_share),
                      static_cast<int>(frame.height * view_share));
  const double cx = centre_x(target) - 1.0;
  const double cy = centre_y(target) - 1.0;
  double x = cx - view.width / 2.0;
  double y = cy - view.height / 2.0;
  const std::array<double, 4> away_x = {cx + target.w / 2.0 + 1.0,
                                        cx - target.w / 2.0 - 1.0 - view.width, x, x};
  const std::array<double, 4> away_y = {y, y, cy + target.h / 2.0 + 1.0,
                                        cy - target.h / 2.0 - 1.0 - view.height};
  x += share * (away_x[side] - x);
  y += share * (away_y[side] - y);
  return {std::clamp(static_cast<int>(std::lround(x)), 0, frame.width - view.width),
          std::clamp(static_cast<int>(std::lround(y)), 0, frame.height - view.height), view.width,
          view.height};
}

// The part of a box (1-based) a view of the frame (0-based pixels) sees, in frame pixels.
cv::Rect2d seen_part(const Box& box, const cv::Rect& view) {
  return cv::Rect2d(box.x - 1.0, box.y - 1.0, box.w, box.h) &
         cv::Rect2d(view.x, view.y, view.width, view.height);
}

// The side the view can leave the target by on every hidden frame, along the frame's longer
// direction where both directions have one (right before left, down before up); none when there
// is no such side.
std::optional<int> side_to_leave(const std::vector<Box>& followed, const cv::Size& frame,
                                 const LongTermCut& cut) {
  std::optional<int> best;
  double most = 0.0;
  for (int side = 0; side < 4; ++side) {
    bool leaves = true;
    for (int f = cut.first; f < cut.first + cut.frames && leaves; ++f) {
      const Box& target = followed[static_cast<std::size_t>(f)];
      const cv::Rect view = view_of(target, frame, side, 1.0);
      leaves = seen_part(target, view).area() <= 0.0;
    }
    const double room = side < 2 ? frame.width : frame.height;
    if (leaves && (!best || room > most)) {
      best = side;
      most = room;
    }
  }
  return best;
}

// The box the cut follows on every frame: the reference band's truth, the last one known where it
// is absent, the first known before it.
std::vector<Box> followed_boxes(const std::array<std::vector<Box>, 2>& truth, std::size_t frames,
                                const Box& known) {
  std::vector<Box> followed(frames, known);
  Box last = known;
  for (std::size_t f = 0; f < frames; ++f) {
    if (const std::optional<Box> r = reference(truth, f)) last = *r;
    followed[f] = last;
  }
  return followed;
}

// A box seen through the view: moved into its coordinates and cut to it, or absent when less
// than a quarter of it is in view.
Box through(const Box& box, const cv::Rect& view) {
  if (!is_valid(box)) return absent_target();
  const cv::Rect2d seen = seen_part(box, view);
  if (seen.area() < in_view * box.w * box.h) return absent_target();
  return {seen.x - view.x + 1.0, seen.y - view.y + 1.0, seen.width, seen.height};
}

Box as_written(const Box& box) { return is_valid(box) ? box : Box{0.0, 0.0, 0.0, 0.0}; }

}  // namespace

void write_long_term_cut(const fs::path& source, const fs::path& out, const LongTermCut& cut) {
  // Never over a sequence, its source least of all.
  if (fs::exists(out) && !fs::is_empty(out))
    throw std::invalid_argument(out.string() + ": not empty; the cut writes a new sequence folder");
  const SequenceFiles files = find_sequence_files(source);
  const std::array<std::vector<Box>, 2> truth = truth_of(source, files);
  const int frames = static_cast<int>(files.frames());
  const int last = cut.first + cut.frames + (cut.kind == CutKind::exit ? pan_frames : 0);
  const int lead = cut.kind == CutKind::exit ? pan_frames : 1;  // frames seen before the cut
  if (cut.first < lead || cut.frames < 1 || last > frames)
    throw std::invalid_argument(source.string() + ": a cut of frames " +
                                std::to_string(cut.first + 1) + " to " + std::to_string(last) +
                                " does not fit its " + std::to_string(frames) + " frames");
  const std::optional<Box> at_first = reference(truth, static_cast<std::size_t>(cut.first));
  if (!at_first)
    throw std::invalid_argument(source.string() + ": no truth at frame " +
                                std::to_string(cut.first + 1) + " to cut from");
  const FrameSet first = decode_frame(files, 0);
  const cv::Size size = first.visible.empty() ? first.infrared.size() : first.visible.size();
  const std::vector<Box> followed = followed_boxes(truth, files.frames(), *at_first);
  std::optional<int> side;
  if (cut.kind == CutKind::exit && !(side = side_to_leave(followed, size, cut)))
    throw std::invalid_argument(source.string() + ": the target cannot leave the view " +
                                "on every frame from " + std::to_string(cut.first + 1) + " to " +
                                std::to_string(cut.first + cut.frames));
  std::array<std::vector<Box>, 2> written;
  for (std::size_t b = 0; b < bands.size(); ++b)
    if (!truth[b].empty()) fs::create_directories(out / bands[b].folder);
  for (int f = 0; f < frames; ++f) {
    const auto i = static_cast<std::size_t>(f);
    FrameSet frame = decode_frame(files, i);
    std::array<cv::Mat*, 2> images = {&frame.visible, &frame.infrared};
    const bool hidden = f >= cut.first && f < cut.first + cut.frames;
    cv::Rect view({0, 0}, size);
    if (cut.kind == CutKind::occlusion && hidden) cover(followed[i], size, images, source, i);
    if (cut.kind == CutKind::exit) view = view_of(followed[i], size, *side, pan_share(f, cut));
    for (std::size_t b = 0; b < bands.size(); ++b) {
      if (truth[b].empty()) continue;
      const Box seen =
          cut.kind == CutKind::occlusion && hidden ? absent_target() : through(truth[b][i], view);
      written[b].push_back(as_written(seen));
      write_png(out / bands[b].folder / base::rgbt234_image_name(i + 1, bands[b].suffix),
                (*images[b])(view));
    }
  }
  for (std::size_t b = 0; b < bands.size(); ++b)
    if (!truth[b].empty()) write_boxes(out / bands[b].truth, written[b]);
  write_boxes(out / "init.txt", truth[0].empty() ? written[1] : written[0]);
}

}  // namespace rgbt::eval
