// OpenCV's KCF and CSRT wrapped as rig trackers, per modality and fused the ways the paper builds.
#include "tracker/baselines/opencv_trackers.h"

#include <functional>
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <stdexcept>

#include "tracker/track_state.h"

namespace rgbt::baselines {
namespace {

using TrackerFactory = std::function<cv::Ptr<cv::Tracker>()>;

enum class Source { visible, infrared };

// Benchmark boxes are 1-based; OpenCV's rectangles are 0-based and must lie inside the image.
cv::Rect to_rect(const Box& box, const cv::Size& image) {
  const cv::Rect rect(static_cast<int>(std::lround(box.x - 1.0)),
                      static_cast<int>(std::lround(box.y - 1.0)),
                      std::max(1, static_cast<int>(std::lround(box.w))),
                      std::max(1, static_cast<int>(std::lround(box.h))));
  return rect & cv::Rect(cv::Point(0, 0), image);
}

Box to_box(const cv::Rect& rect) {
  return Box{rect.x + 1.0, rect.y + 1.0, static_cast<double>(rect.width),
             static_cast<double>(rect.height)};
}

TrackerFactory kcf(const BaselineOptions& options) {
  return [threshold = options.kcf_detect_threshold] {
    cv::TrackerKCF::Params params;
    params.detect_thresh = threshold;
    return cv::Ptr<cv::Tracker>(cv::TrackerKCF::create(params));
  };
}

TrackerFactory csrt() {
  return [] { return cv::Ptr<cv::Tracker>(cv::TrackerCSRT::create()); };
}

// CSRT over a composite image: HOG of its grey mix and the raw channels see both bands.
TrackerFactory csrt_over_channels() {
  return [] {
    cv::TrackerCSRT::Params params;
    params.use_hog = true;
    params.use_color_names = false;
    params.use_gray = false;
    params.use_rgb = true;
    return cv::Ptr<cv::Tracker>(cv::TrackerCSRT::create(params));
  };
}

// Turns the rig's frames into the one image an OpenCV tracker reads, in buffers it keeps.
using ImageMaker = std::function<const cv::Mat&(const FrameSet&)>;

// One band; thermal grey is expanded to three channels for KCF's colour names.
ImageMaker band_image(Source source) {
  return [source, colour = cv::Mat()](const FrameSet& frames) mutable -> const cv::Mat& {
    const cv::Mat& band = source == Source::visible ? frames.visible : frames.infrared;
    if (band.empty()) {
      throw std::invalid_argument(source == Source::visible ? "this tracker needs visible frames"
                                                            : "this tracker needs infrared frames");
    }
    if (band.channels() == 3) return band;
    cv::cvtColor(band, colour, cv::COLOR_GRAY2BGR);
    return colour;
  };
}

// Feature-level fusion: a composite of visible luma, thermal and their mean, so that one
// tracker's features span both bands. A missing band is stood in for by the other.
ImageMaker composite_image() {
  return [luma = cv::Mat(), mean = cv::Mat(),
          composite = cv::Mat()](const FrameSet& frames) mutable -> const cv::Mat& {
    if (frames.visible.empty() && frames.infrared.empty()) {
      throw std::invalid_argument("csrt-fused needs visible or infrared frames");
    }
    if (!frames.visible.empty()) cv::cvtColor(frames.visible, luma, cv::COLOR_BGR2GRAY);
    const cv::Mat& visible = frames.visible.empty() ? frames.infrared : luma;
    const cv::Mat& thermal = frames.infrared.empty() ? luma : frames.infrared;
    cv::addWeighted(visible, 0.5, thermal, 0.5, 0.0, mean);
    const cv::Mat channels[] = {visible, thermal, mean};
    cv::merge(channels, 3, composite);
    return composite;
  };
}

// One OpenCV tracker on the image `make_image` builds; a new instance on every init().
class OpenCvTracker final : public Tracker {
 public:
  OpenCvTracker(Modalities uses, ImageMaker make_image, TrackerFactory factory)
      : uses_(uses), make_image_(std::move(make_image)), factory_(std::move(factory)) {}

  Modalities uses() const override { return uses_; }

  void init(const FrameSet& frames, const Box& target) override {
    const cv::Mat& image = make_image_(frames);
    tracker_ = factory_();
    tracker_->init(image, to_rect(target, image.size()));
    last_ = target;
  }

  TrackResult update(const FrameSet& frames) override {
    cv::Rect rect;
    // OpenCV's success flag is all these trackers report of themselves.
    if (!tracker_->update(make_image_(frames), rect)) return {last_, 0.0, TrackState::lost};
    last_ = to_box(rect);
    return {last_, 1.0, TrackState::tracking};
  }

 private:
  Modalities uses_;
  ImageMaker make_image_;
  TrackerFactory factory_;
  cv::Ptr<cv::Tracker> tracker_;
  Box last_;
};

std::unique_ptr<Tracker> single_band(Source source, TrackerFactory factory) {
  return std::make_unique<OpenCvTracker>(
      Modalities{source == Source::visible, source == Source::infrared}, band_image(source),
      std::move(factory));
}

// The paper's two-stream fusion: one tracker per band, their boxes averaged. With one band
// missing from the input it follows the other alone.
class TwoStream final : public Tracker {
 public:
  explicit TwoStream(const TrackerFactory& factory)
      : visible_(single_band(Source::visible, factory)),
        infrared_(single_band(Source::infrared, factory)) {}

  Modalities uses() const override { return {true, true}; }

  void init(const FrameSet& frames, const Box& target) override {
    if (!frames.visible.empty()) visible_->init(frames, target);
    if (!frames.infrared.empty()) infrared_->init(frames, target);
  }

  TrackResult update(const FrameSet& frames) override {
    if (frames.infrared.empty()) return visible_->update(frames);
    if (frames.visible.empty()) return infrared_->update(frames);
    const TrackResult v = visible_->update(frames);
    const TrackResult i = infrared_->update(frames);
    const Box mean{(v.box.x + i.box.x) / 2.0, (v.box.y + i.box.y) / 2.0, (v.box.w + i.box.w) / 2.0,
                   (v.box.h + i.box.h) / 2.0};
    // The share of the two that report success.
    const double share = (v.confidence + i.confidence) / 2.0;
    return {mean, share, state_of_success_share(share)};
  }

 private:
  std::unique_ptr<Tracker> visible_;
  std::unique_ptr<Tracker> infrared_;
};

}  // namespace

const std::vector<std::string>& baseline_names() {
  static const std::vector<std::string> names = {"kcf",      "csrt",      "kcf-t",     "csrt-t",
                                                 "kcf-rgbt", "csrt-rgbt", "csrt-fused"};
  return names;
}

std::unique_ptr<Tracker> make_baseline(const std::string& name, const BaselineOptions& options) {
  if (name == "kcf") return single_band(Source::visible, kcf(options));
  if (name == "csrt") return single_band(Source::visible, csrt());
  if (name == "kcf-t") return single_band(Source::infrared, kcf(options));
  if (name == "csrt-t") return single_band(Source::infrared, csrt());
  if (name == "kcf-rgbt") return std::make_unique<TwoStream>(kcf(options));
  if (name == "csrt-rgbt") return std::make_unique<TwoStream>(csrt());
  if (name == "csrt-fused") {
    return std::make_unique<OpenCvTracker>(Modalities{true, true}, composite_image(),
                                           csrt_over_channels());
  }
  std::string known;
  for (const std::string& n : baseline_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown tracker \"" + name + "\": expected one of " + known);
}

}  // namespace rgbt::baselines
