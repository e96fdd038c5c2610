// The live view's JPEGs, encoded once per view frame on the console's own thread and shared by
// every viewer (a slow viewer gets the newest picture, never a queue): the CCD, the thermal band
// and a blend of the two, at most the configured width, with the box, its confidence, the
// modality weights and, on the simulated rig, the true box drawn on.
#pragma once

#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "operator/console/console_settings.h"
#include "operator/console/view_frames.h"
#include "operator/http/band_pictures.h"

namespace rgbt::op {

enum class ViewBand { visible, infrared, blend };

using Jpeg = std::shared_ptr<const std::vector<unsigned char>>;

class ViewEncoder {
 public:
  // Until the first frame, each band shows a "no picture yet" frame of the view's size.
  ViewEncoder(ViewFrames& frames, const ConsoleSettings& settings, int width, int height);
  ~ViewEncoder();
  ViewEncoder(const ViewEncoder&) = delete;
  ViewEncoder& operator=(const ViewEncoder&) = delete;

  // The newest JPEG of `band` once its number passes `after`, or null after `timeout`.
  Jpeg next(ViewBand band, std::uint64_t& after, std::chrono::milliseconds timeout);

 private:
  void run();
  void encode(const ViewFrame& frame);
  void publish(std::array<Jpeg, 3> jpegs);

  ViewFrames& frames_;
  const double scale_;
  const std::chrono::nanoseconds tick_;
  const cv::Size view_size_;
  std::mutex mutex_;
  std::condition_variable published_;
  std::array<Jpeg, 3> jpegs_;
  std::uint64_t number_ = 0;
  bool done_ = false;
  std::thread thread_;
};

}  // namespace rgbt::op
