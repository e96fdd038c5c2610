// Pacing recorded frames out like a camera, on the rig's clock, with seeded faults.
#include "drivers/camera/file_camera.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rgbt::drivers {
namespace {

bool every(int n, std::uint64_t number) {
  return n > 0 && number % static_cast<std::uint64_t>(n) == 0;
}

template <typename T>
void parse_number(std::string_view key, std::string_view text, T& out) {
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), out);
  if (error != std::errc{} || end != text.data() + text.size() || text.empty())
    throw std::invalid_argument("fault \"" + std::string(key) + "\": \"" + std::string(text) +
                                "\" is not a number");
}

}  // namespace

FileCameraFaults parse_faults(std::string_view spec) {
  FileCameraFaults faults;
  while (!spec.empty()) {
    const std::size_t comma = spec.find(',');
    const std::string_view item = spec.substr(0, comma);
    spec = comma == std::string_view::npos ? std::string_view{} : spec.substr(comma + 1);
    const std::size_t equals = item.find('=');
    const std::string_view key = item.substr(0, equals);
    const std::string_view value =
        equals == std::string_view::npos ? std::string_view{} : item.substr(equals + 1);
    if (key == "seed") {
      parse_number(key, value, faults.seed);
    } else if (key == "drop_every") {
      parse_number(key, value, faults.drop_every);
    } else if (key == "drop_probability") {
      parse_number(key, value, faults.drop_probability);
    } else if (key == "stall_every") {
      parse_number(key, value, faults.stall_every);
    } else if (key == "stall_ms") {
      parse_number(key, value, faults.stall_ms);
    } else if (key == "corrupt_every") {
      parse_number(key, value, faults.corrupt_every);
    } else if (key == "jitter_us") {
      parse_number(key, value, faults.jitter_us);
    } else if (key == "flat_field_every_s") {
      parse_number(key, value, faults.flat_field_every_s);
    } else if (key == "flat_field_ms") {
      parse_number(key, value, faults.flat_field_ms);
    } else {
      throw std::invalid_argument(
          "unknown fault \"" + std::string(key) +
          "\" (seed, drop_every, drop_probability, stall_every, stall_ms, corrupt_every, "
          "jitter_us, flat_field_every_s, flat_field_ms)");
    }
  }
  return faults;
}

FileCamera::FileCamera(FileCameraOptions options, rt::Clock& clock)
    : options_(options), clock_(clock) {}

void FileCamera::configure(const CameraConfig& config) {
  std::unique_ptr<RecordedFrames> recording = open_recording(config.device, options_.first_frames);
  // An empty container is well-formed, but a camera has nothing to serve or pace from it.
  if (recording->frames() == 0) throw std::runtime_error(config.device + ": no frames to serve");
  recording_ = std::move(recording);
  const RecordedFrames& r = *recording_;
  const FrameLayout& layout = r.layout();
  fps_ = options_.fps > 0 ? options_.fps : (r.nominal_fps() > 0 ? r.nominal_fps() : 30.0);
  by_timestamps_ = options_.pacing == Pacing::recorded && r.has_timestamps();
  const std::size_t n = r.frames();
  if (by_timestamps_) {
    // A lap is the span plus one mean interval. Frames less than a microsecond apart on average
    // are no camera's (the fastest sensors run a few thousand frames a second): there the lap
    // closes with the nominal period, so that looped time still moves on to a deadline.
    const std::int64_t span = r.timestamp_ns(n - 1) - r.timestamp_ns(0);
    const std::int64_t mean_interval = n > 1 ? span / static_cast<std::int64_t>(n - 1) : 0;
    constexpr std::int64_t closest_exposures_ns = 1000;
    lap_ns_ =
        span + (mean_interval >= closest_exposures_ns ? mean_interval
                                                      : static_cast<std::int64_t>(1e9 / fps_));
  }
  granted_ = config;
  granted_.width = layout.width;
  granted_.height = layout.height;
  granted_.format = layout.format;
  granted_.fps = static_cast<int>(std::lround(fps_));
  granted_.buffers = 1;
  torn_.assign(layout.frame_bytes(), 0);
}

void FileCamera::start() {
  if (!recording_) throw std::runtime_error("start() before configure()");
  streaming_ = true;
  sequence_ = 0;
  start_ns_ = clock_.now_ns();
  stalled_until_ns_ = start_ns_;
  random_.reseed(options_.faults.seed);
  planned_ = {};
}

// When frame `sequence` was exposed, from the start of the stream; nothing once that passes
// 2^62 ns (a recording of a long span looped many times on the virtual clock), which leaves the
// stalls and jitter added to it inside 64 bits.
std::optional<std::int64_t> FileCamera::offset_ns(std::uint64_t sequence) const {
  constexpr std::int64_t last_offset_ns = std::int64_t{1} << 62;
  if (!by_timestamps_) {
    const double offset = static_cast<double>(sequence) * 1e9 / fps_;
    if (!(offset < static_cast<double>(last_offset_ns))) return std::nullopt;
    return static_cast<std::int64_t>(offset);
  }
  const std::uint64_t n = recording_->frames();
  const std::int64_t into_lap =
      recording_->timestamp_ns(sequence % n) - recording_->timestamp_ns(0);
  std::int64_t laps_ns = 0;
  std::int64_t offset = 0;
  if (__builtin_mul_overflow(static_cast<std::int64_t>(sequence / n), lap_ns_, &laps_ns) ||
      __builtin_add_overflow(laps_ns, into_lap, &offset) || offset > last_offset_ns)
    return std::nullopt;
  return offset;
}

bool FileCamera::in_flat_field_pause(std::int64_t offset) const {
  const FileCameraFaults& f = options_.faults;
  if (f.flat_field_every_s <= 0 || f.flat_field_ms <= 0) return false;
  const auto period = static_cast<std::int64_t>(f.flat_field_every_s * 1e9);
  return offset >= period && offset % period < static_cast<std::int64_t>(f.flat_field_ms * 1e6);
}

void FileCamera::plan_next(std::int64_t offset) {
  const FileCameraFaults& f = options_.faults;
  const std::uint64_t number = sequence_ + 1;
  Planned p;
  p.ready = true;
  p.exposure_ns = options_.pacing == Pacing::unpaced ? clock_.now_ns() : start_ns_ + offset;
  p.deliver_ns = std::max(p.exposure_ns, stalled_until_ns_);
  if (every(f.stall_every, number)) {
    p.deliver_ns =
        std::max(p.deliver_ns, p.exposure_ns + static_cast<std::int64_t>(f.stall_ms * 1e6));
    stalled_until_ns_ = p.deliver_ns;
  }
  const double draw = random_.uniform();
  p.drop = every(f.drop_every, number) || draw < f.drop_probability;
  p.corrupt = every(f.corrupt_every, number);
  p.jitter_ns = static_cast<std::int64_t>((2.0 * random_.uniform() - 1.0) * f.jitter_us * 1e3);
  planned_ = p;
}

// A torn transfer: a band of an eighth of the rows overwritten with noise, at a random row.
void FileCamera::fill(CameraFrame& frame) {
  const std::size_t k = sequence_ % recording_->frames();
  frame = recorded_frame(*recording_, k);
  if (planned_.corrupt) {
    const FrameLayout& layout = recording_->layout();
    std::memcpy(torn_.data(), frame.data, torn_.size());
    const auto rows = static_cast<std::size_t>(std::max(1, layout.height / 8));
    const auto first =
        static_cast<std::size_t>(random_.uniform() * static_cast<double>(layout.height - rows));
    for (std::size_t i = first * layout.stride; i < (first + rows) * layout.stride; ++i)
      torn_[i] = static_cast<std::uint8_t>(random_.uniform() * 256.0);
    frame.data = torn_.data();
    frame.flags |= frame_flags::injected_fault;
  }
  if (gap_since(counters_, dropped_at_delivery_)) frame.flags |= frame_flags::after_gap;
  frame.timestamp_ns = planned_.exposure_ns + planned_.jitter_ns;
  frame.sequence = sequence_;
}

NextStatus FileCamera::next(std::int64_t deadline_ns, CameraFrame& frame) {
  while (true) {
    if (!streaming_ || (!options_.loop && sequence_ >= recording_->frames()))
      return NextStatus::lost;
    const std::optional<std::int64_t> offset = offset_ns(sequence_);
    if (!offset) return NextStatus::lost;  // the stream's time is spent
    if (!planned_.ready) plan_next(*offset);
    if (in_flat_field_pause(*offset)) {
      ++sequence_;
      ++counters_.dropped;
      planned_.ready = false;
      continue;
    }
    if (planned_.deliver_ns > deadline_ns) {
      clock_.sleep_until_ns(deadline_ns);
      ++counters_.timed_out;
      return NextStatus::timeout;
    }
    clock_.sleep_until_ns(planned_.deliver_ns);
    planned_.ready = false;
    if (planned_.drop) {
      ++sequence_;
      ++counters_.dropped;
      continue;
    }
    fill(frame);
    ++sequence_;
    ++counters_.delivered;
    return NextStatus::frame;
  }
}

}  // namespace rgbt::drivers
