// The in-memory V4L2 device: formats adjusted like a driver, mmap buffers, a queue, and faults.
#include "drivers/camera/fake_v4l2_io.h"

#include <linux/videodev2.h>
#include <sys/mman.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <optional>

#include "drivers/camera/pixel_format.h"
#include "rt/monotonic_clock.h"

namespace rgbt::drivers {
namespace {

constexpr off_t buffer_offset_step = 1 << 16;

bool hits(int every, int frame) { return every > 0 && frame % every == 0; }

// The wall clock, for a driver that stamps with it (V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN).
std::int64_t realtime_ns() {
  timespec now{};
  clock_gettime(CLOCK_REALTIME, &now);
  return now.tv_sec * 1'000'000'000LL + now.tv_nsec;
}

// MJPEG frames are sized for their worst case, as two bytes a pixel; so is Y16_BE, the one
// format listed that the rig has no name for.
std::uint32_t buffer_bytes_per_pixel(std::uint32_t fourcc) {
  const std::optional<PixelFormat> known = pixel_format_of(fourcc);
  const std::uint32_t bytes = known ? bytes_per_pixel(*known) : 0;
  return bytes > 0 ? bytes : 2;
}

// Y16_BE as vivid lists it: a code with bit 31 set, which no listing may print as a character.
constexpr std::array<std::uint32_t, 8> formats = {
    V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_UYVY,   V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_GREY,
    V4L2_PIX_FMT_Y16,  V4L2_PIX_FMT_Y16_BE, V4L2_PIX_FMT_RGB24, V4L2_PIX_FMT_BGR24};
constexpr std::array<std::array<std::uint32_t, 2>, 2> sizes = {{{640, 480}, {320, 240}}};
constexpr std::array<std::uint32_t, 2> rates = {30, 15};

bool supported(std::uint32_t fourcc) {
  return std::find(formats.begin(), formats.end(), fourcc) != formats.end();
}

int enumerate_format(void* argument) {
  auto* format = static_cast<v4l2_fmtdesc*>(argument);
  if (format->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || format->index >= formats.size()) {
    errno = EINVAL;
    return -1;
  }
  format->pixelformat = formats[format->index];
  std::snprintf(reinterpret_cast<char*>(format->description), sizeof format->description, "fake %s",
                fourcc_text(format->pixelformat).c_str());
  return 0;
}

int enumerate_size(void* argument) {
  auto* size = static_cast<v4l2_frmsizeenum*>(argument);
  if (!supported(size->pixel_format) || size->index >= sizes.size()) {
    errno = EINVAL;
    return -1;
  }
  size->type = V4L2_FRMSIZE_TYPE_DISCRETE;
  size->discrete = {sizes[size->index][0], sizes[size->index][1]};
  return 0;
}

int enumerate_interval(void* argument) {
  auto* interval = static_cast<v4l2_frmivalenum*>(argument);
  if (!supported(interval->pixel_format) || interval->index >= rates.size()) {
    errno = EINVAL;
    return -1;
  }
  interval->type = V4L2_FRMIVAL_TYPE_DISCRETE;
  interval->discrete = {1, rates[interval->index]};
  return 0;
}

}  // namespace

FakeV4l2Io::FakeV4l2Io(std::string path, FakeV4l2Faults faults)
    : path_(std::move(path)), faults_(faults), storm_left_(faults.eintr_storm) {}

int FakeV4l2Io::fail(int error) {
  errno = error;
  return -1;
}

// Every call fails `eintr_storm` times before it goes through.
bool FakeV4l2Io::storm() {
  if (storm_left_ > 0) {
    --storm_left_;
    errno = EINTR;
    return true;
  }
  storm_left_ = faults_.eintr_storm;
  return false;
}

int FakeV4l2Io::open(const char* path, int) {
  if (path_ != path) return fail(ENOENT);
  if (unplugged_ && ++failed_opens_ <= faults_.replug_after_opens) return fail(ENOENT);
  unplugged_ = false;
  if (open_) return fail(EBUSY);
  open_ = true;
  return descriptor;
}

int FakeV4l2Io::close(int fd) {
  if (fd != descriptor || !open_) return fail(EBADF);
  open_ = false;
  streaming_ = false;
  queue_size_ = 0;
  return 0;
}

int FakeV4l2Io::ioctl(int fd, unsigned long request, void* argument) {
  if (fd != descriptor || !open_) return fail(EBADF);
  if (storm()) return -1;
  if (unplugged_) return fail(ENODEV);
  switch (request) {
    case VIDIOC_QUERYCAP: {
      auto* capability = static_cast<v4l2_capability*>(argument);
      *capability = {};
      std::strncpy(reinterpret_cast<char*>(capability->driver), "rgbt-fake",
                   sizeof capability->driver - 1);
      capability->device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
      capability->capabilities = capability->device_caps | V4L2_CAP_DEVICE_CAPS;
      return 0;
    }
    case VIDIOC_ENUM_FMT:
      return enumerate_format(argument);
    case VIDIOC_ENUM_FRAMESIZES:
      return enumerate_size(argument);
    case VIDIOC_ENUM_FRAMEINTERVALS:
      return enumerate_interval(argument);
    case VIDIOC_S_FMT:
      return set_format(argument);
    case VIDIOC_S_PARM: {
      // As vivid does: the fastest listed rate not above the one asked, else the slowest listed.
      // A driver grants only what it lists; what it returns is what it runs at.
      auto* rate = static_cast<v4l2_streamparm*>(argument);
      v4l2_fract& period = rate->parm.capture.timeperframe;
      if (period.denominator == 0 || period.numerator == 0) period = {1, 30};
      const double asked = static_cast<double>(period.denominator) / period.numerator;
      fps_ = rates.back();
      for (const std::uint32_t listed : rates) {
        if (listed <= asked) fps_ = std::max(fps_, listed);
      }
      period = {1, fps_};
      return 0;
    }
    case VIDIOC_REQBUFS:
      return request_buffers(argument);
    case VIDIOC_QUERYBUF:
      return query_buffer(argument);
    case VIDIOC_QBUF:
      return queue(argument);
    case VIDIOC_DQBUF:
      return dequeue(argument);
    case VIDIOC_STREAMON:
      if (buffers_.empty()) return fail(EINVAL);
      streaming_ = true;
      stream_start_ns_ = rt::monotonic_ns();
      return 0;
    case VIDIOC_STREAMOFF:
      streaming_ = false;
      queue_size_ = 0;
      return 0;
    default:
      return fail(ENOTTY);
  }
}

// Like a driver: an unknown format becomes YUYV, sizes are clamped and rounded, lines padded.
int FakeV4l2Io::set_format(void* argument) {
  auto* format = static_cast<v4l2_format*>(argument);
  if (format->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return fail(EINVAL);
  if (streaming_) return fail(EBUSY);
  v4l2_pix_format& pix = format->fmt.pix;
  if (!supported(pix.pixelformat)) pix.pixelformat = V4L2_PIX_FMT_YUYV;
  const auto multiple = static_cast<std::uint32_t>(std::max(1, faults_.width_multiple));
  pix.width =
      std::max(multiple, std::min(pix.width, static_cast<std::uint32_t>(faults_.max_width)) /
                             multiple * multiple);
  pix.height = std::max(1u, std::min(pix.height, 1080u));
  fourcc_ = pix.pixelformat;
  bytes_per_pixel_ = buffer_bytes_per_pixel(fourcc_);
  width_ = pix.width;
  height_ = pix.height;
  // A negative padding makes lines shorter than their pixels, as a buggy driver might; never
  // below nothing.
  const std::int64_t line = std::int64_t{width_} * bytes_per_pixel_ + faults_.line_padding;
  bytes_per_line_ = fourcc_ == V4L2_PIX_FMT_MJPEG
                        ? 0
                        : static_cast<std::uint32_t>(std::max<std::int64_t>(0, line));
  image_size_ = fourcc_ == V4L2_PIX_FMT_MJPEG ? width_ * height_ * bytes_per_pixel_
                                              : bytes_per_line_ * height_;
  pix.bytesperline = bytes_per_line_;
  pix.sizeimage = image_size_;
  pix.field = V4L2_FIELD_NONE;
  return 0;
}

int FakeV4l2Io::request_buffers(void* argument) {
  auto* request = static_cast<v4l2_requestbuffers*>(argument);
  if (request->memory != V4L2_MEMORY_MMAP) return fail(EINVAL);
  if (streaming_) return fail(EBUSY);
  request->count =
      std::min({request->count, faults_.max_buffers, static_cast<std::uint32_t>(queued_.size())});
  // Freeing (a count of 0) allocates nothing, whatever size the format has.
  buffers_.assign(request->count, {});
  for (std::vector<std::uint8_t>& buffer : buffers_) buffer.assign(image_size_, 0);
  queue_size_ = 0;
  return 0;
}

int FakeV4l2Io::query_buffer(void* argument) {
  auto* buffer = static_cast<v4l2_buffer*>(argument);
  if (buffer->index >= buffers_.size()) return fail(EINVAL);
  buffer->length = image_size_;
  buffer->m.offset = static_cast<std::uint32_t>(buffer->index * buffer_offset_step);
  return 0;
}

int FakeV4l2Io::queue(void* argument) {
  const auto* buffer = static_cast<v4l2_buffer*>(argument);
  if (buffer->index >= buffers_.size()) return fail(EINVAL);
  for (std::size_t k = 0; k < queue_size_; ++k) {
    if (queued_[(queue_head_ + k) % queued_.size()] == buffer->index) return fail(EINVAL);
  }
  queued_[(queue_head_ + queue_size_++) % queued_.size()] = buffer->index;
  queued_at_ns_[buffer->index] = rt::monotonic_ns();
  return 0;
}

int FakeV4l2Io::dequeue(void* argument) {
  if (!streaming_) return fail(EINVAL);
  if (queue_size_ == 0) return fail(EAGAIN);
  drop_frames_that_found_no_buffer();
  const std::int64_t now_ns = rt::monotonic_ns();
  const std::int64_t ready_ns = ready_at_ns();
  if (now_ns < ready_ns) return fail(EAGAIN);
  const int frame = produced_ + 1;
  if (faults_.unplug_at > 0 && frame >= faults_.unplug_at) {
    faults_.unplug_at = 0;
    unplugged_ = true;
    failed_opens_ = 0;
    return fail(ENODEV);
  }
  auto* buffer = static_cast<v4l2_buffer*>(argument);
  const std::uint32_t index = queued_[queue_head_];
  queue_head_ = (queue_head_ + 1) % queued_.size();
  --queue_size_;
  produced_ = frame;
  fill(index);
  if (frame == faults_.sequence_jump_at) sequence_ += faults_.sequence_jump;
  buffer->index = index;
  buffer->bytesused = hits(faults_.short_frame_every, frame) ? image_size_ / 4 : image_size_;
  buffer->flags = V4L2_BUF_FLAG_MAPPED | V4L2_BUF_FLAG_DONE |
                  (faults_.realtime_timestamps ? V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN
                                               : V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC) |
                  (hits(faults_.error_flag_every, frame) ? V4L2_BUF_FLAG_ERROR : 0u);
  buffer->sequence = faults_.never_set_sequence ? 0 : sequence_++;
  buffer->field = V4L2_FIELD_NONE;
  // As a driver does, a frame is stamped when its capture ended, however late it is dequeued.
  const std::int64_t stamp_ns = faults_.realtime_timestamps ? realtime_ns()
                                : faults_.paced             ? ready_ns
                                                            : now_ns;
  buffer->timestamp.tv_sec = stamp_ns / 1'000'000'000;
  buffer->timestamp.tv_usec = stamp_ns % 1'000'000'000 / 1000;
  return 0;
}

// The frame's number in its first four bytes, so a test can tell which frame it was handed.
void FakeV4l2Io::fill(std::uint32_t index) {
  std::vector<std::uint8_t>& memory = buffers_[index];
  std::fill(memory.begin(), memory.end(), static_cast<std::uint8_t>(produced_ & 0xff));
  const auto number = static_cast<std::uint32_t>(produced_);
  std::memcpy(memory.data(), &number, std::min<std::size_t>(sizeof number, memory.size()));
}

void* FakeV4l2Io::mmap(std::size_t length, int fd, off_t offset) {
  const auto index = static_cast<std::size_t>(offset / buffer_offset_step);
  if (fd != descriptor || !open_ || index >= buffers_.size() || length > buffers_[index].size()) {
    errno = EINVAL;
    return MAP_FAILED;
  }
  ++mapped_;
  return buffers_[index].data();
}

int FakeV4l2Io::munmap(void*, std::size_t) {
  --mapped_;
  return 0;
}

// A paced frame that ended before the oldest queued buffer was queued found every buffer full, as
// when the reader fell behind: the driver dropped it, and the sequence shows the gap.
void FakeV4l2Io::drop_frames_that_found_no_buffer() {
  if (!faults_.paced) return;
  const std::int64_t queued_at = queued_at_ns_[queued_[queue_head_]];
  while (ready_at_ns() < queued_at) {
    ++produced_;
    ++sequence_;
  }
}

std::int64_t FakeV4l2Io::ready_at_ns() const {
  return faults_.paced
             ? stream_start_ns_ + static_cast<std::int64_t>(produced_) * 1'000'000'000 / fps_
             : 0;
}

int FakeV4l2Io::poll(int fd, int timeout_ms) {
  if (fd != descriptor || !open_) return fail(EBADF);
  if (storm()) return -1;
  // A streaming device with nothing queued, or an unplugged one, reports POLLERR at once.
  if (unplugged_ || !streaming_ || queue_size_ == 0) return 1;
  const int frame = produced_ + 1;
  if (hits(faults_.poll_timeout_every, frame) && timed_out_frame_ != frame) {
    timed_out_frame_ = frame;
    return 0;
  }
  const std::int64_t deadline =
      rt::monotonic_ns() + static_cast<std::int64_t>(timeout_ms) * 1'000'000;
  if (ready_at_ns() > deadline) {
    rt::sleep_until_ns(deadline);
    return 0;
  }
  rt::sleep_until_ns(ready_at_ns());
  return 1;
}

std::unique_ptr<V4l2Io> v4l2_io_for(const std::string& device) {
  if (device != "fake") return std::make_unique<LinuxV4l2Io>();
  FakeV4l2Faults paced;
  paced.paced = true;
  return std::make_unique<FakeV4l2Io>(device, paced);
}

}  // namespace rgbt::drivers
