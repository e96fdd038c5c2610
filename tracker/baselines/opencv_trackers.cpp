// OpenCV's KCF and CSRT wrapped as rig trackers, per modality and fused the ways the paper builds.
#include "tracker/baselines/opencv_trackers.h"

#include <functional>
#include <opencv2/imgproc.hpp>
#include <opencv2/tracking.hpp>
#include <stdexcept>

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

// One OpenCV tracker on one band; thermal grey is expanded to three channels for KCF's colour
// names.
class SingleStream final : public Tracker {
 public:
  SingleStream(Source source, TrackerFactory factory)
      : source_(source), factory_(std::move(factory)) {}

  Modalities uses() const override {
    return {source_ == Source::visible, source_ == Source::infrared};
  }

  void init(const FrameSet& frames, const Box& target) override {
    const cv::Mat& image = prepare(frames);
    tracker_ = factory_();
    tracker_->init(image, to_rect(target, image.size()));
    last_ = target;
  }

  TrackResult update(const FrameSet& frames) override {
    cv::Rect rect;
    if (!tracker_->update(prepare(frames), rect)) return {last_, 0.0};
    last_ = to_box(rect);
    return {last_, 1.0};
  }

 private:
  const cv::Mat& prepare(const FrameSet& frames) {
    const cv::Mat& band = source_ == Source::visible ? frames.visible : frames.infrared;
    if (band.empty()) {
      throw std::invalid_argument(source_ == Source::visible
                                      ? "this tracker needs visible frames"
                                      : "this tracker needs infrared frames");
    }
    if (band.channels() == 3) return band;
    cv::cvtColor(band, colour_, cv::COLOR_GRAY2BGR);
    return colour_;
  }

  Source source_;
  TrackerFactory factory_;
  cv::Ptr<cv::Tracker> tracker_;
  cv::Mat colour_;
  Box last_;
};

// The paper's two-stream fusion: one tracker per band, their boxes averaged. With one band
// missing from the input it follows the other alone.
class TwoStream final : public Tracker {
 public:
  explicit TwoStream(const TrackerFactory& factory)
      : visible_(Source::visible, factory), infrared_(Source::infrared, factory) {}

  Modalities uses() const override { return {true, true}; }

  void init(const FrameSet& frames, const Box& target) override {
    if (!frames.visible.empty()) visible_.init(frames, target);
    if (!frames.infrared.empty()) infrared_.init(frames, target);
  }

  TrackResult update(const FrameSet& frames) override {
    if (frames.infrared.empty()) return visible_.update(frames);
    if (frames.visible.empty()) return infrared_.update(frames);
    const TrackResult v = visible_.update(frames);
    const TrackResult i = infrared_.update(frames);
    const Box mean{(v.box.x + i.box.x) / 2.0, (v.box.y + i.box.y) / 2.0, (v.box.w + i.box.w) / 2.0,
                   (v.box.h + i.box.h) / 2.0};
    return {mean, (v.confidence + i.confidence) / 2.0};
  }

 private:
  SingleStream visible_;
  SingleStream infrared_;
};

// Feature-level fusion: one CSRT on a composite of visible luma, thermal and their mean.
class FusedCsrt final : public Tracker {
 public:
  Modalities uses() const override { return {true, true}; }

  void init(const FrameSet& frames, const Box& target) override {
    compose(frames);
    tracker_ = csrt_over_channels()();
    tracker_->init(composite_, to_rect(target, composite_.size()));
    last_ = target;
  }

  TrackResult update(const FrameSet& frames) override {
    compose(frames);
    cv::Rect rect;
    if (!tracker_->update(composite_, rect)) return {last_, 0.0};
    last_ = to_box(rect);
    return {last_, 1.0};
  }

 private:
  void compose(const FrameSet& frames) {
    if (frames.visible.empty() && frames.infrared.empty()) {
      throw std::invalid_argument("csrt-fused needs visible or infrared frames");
    }
    if (!frames.visible.empty()) cv::cvtColor(frames.visible, luma_, cv::COLOR_BGR2GRAY);
    const cv::Mat& luma = frames.visible.empty() ? frames.infrared : luma_;
    const cv::Mat& thermal = frames.infrared.empty() ? luma_ : frames.infrared;
    cv::addWeighted(luma, 0.5, thermal, 0.5, 0.0, mean_);
    const cv::Mat channels[] = {luma, thermal, mean_};
    cv::merge(channels, 3, composite_);
  }

  cv::Ptr<cv::Tracker> tracker_;
  cv::Mat luma_;
  cv::Mat mean_;
  cv::Mat composite_;
  Box last_;
};

}  // namespace

const std::vector<std::string>& baseline_names() {
  static const std::vector<std::string> names = {"kcf",      "csrt",      "kcf-t",     "csrt-t",
                                                 "kcf-rgbt", "csrt-rgbt", "csrt-fused"};
  return names;
}

std::unique_ptr<Tracker> make_baseline(const std::string& name, const BaselineOptions& options) {
  if (name == "kcf") return std::make_unique<SingleStream>(Source::visible, kcf(options));
  if (name == "csrt") return std::make_unique<SingleStream>(Source::visible, csrt());
  if (name == "kcf-t") return std::make_unique<SingleStream>(Source::infrared, kcf(options));
  if (name == "csrt-t") return std::make_unique<SingleStream>(Source::infrared, csrt());
  if (name == "kcf-rgbt") return std::make_unique<TwoStream>(kcf(options));
  if (name == "csrt-rgbt") return std::make_unique<TwoStream>(csrt());
  if (name == "csrt-fused") return std::make_unique<FusedCsrt>();
  std::string known;
  for (const std::string& n : baseline_names()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown tracker \"" + name + "\": expected one of " + known);
}

}  // namespace rgbt::baselines
