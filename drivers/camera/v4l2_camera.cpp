// V4L2 capture: QUERYCAP, S_FMT read back, S_PARM, REQBUFS + mmap, poll/DQBUF/QBUF, and recovery.
#include "drivers/camera/v4l2_camera.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

#include "drivers/camera/pixel_format.h"
#include "rt/monotonic_clock.h"

namespace rgbt::drivers {
namespace {

// The rig's pixel formats are V4L2's, code for code: the kernel's header is read here only.
static_assert(fourcc_of(PixelFormat::yuyv) == V4L2_PIX_FMT_YUYV);
static_assert(fourcc_of(PixelFormat::uyvy) == V4L2_PIX_FMT_UYVY);
static_assert(fourcc_of(PixelFormat::mjpeg) == V4L2_PIX_FMT_MJPEG);
static_assert(fourcc_of(PixelFormat::grey) == V4L2_PIX_FMT_GREY);
static_assert(fourcc_of(PixelFormat::y16) == V4L2_PIX_FMT_Y16);
static_assert(fourcc_of(PixelFormat::rgb24) == V4L2_PIX_FMT_RGB24);
static_assert(fourcc_of(PixelFormat::bgr24) == V4L2_PIX_FMT_BGR24);

constexpr std::int64_t first_backoff_ns = 10'000'000;    // 10 ms, doubling…
constexpr std::int64_t last_backoff_ns = 1'000'000'000;  // …up to 1 s

v4l2_buffer mmap_buffer(int index = 0) {
  v4l2_buffer buffer{};
  buffer.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buffer.memory = V4L2_MEMORY_MMAP;
  buffer.index = static_cast<std::uint32_t>(index);
  return buffer;
}

bool is_compressed(PixelFormat format) { return format == PixelFormat::mjpeg; }

// What is wrong with a granted format that no frame of it could be read safely; empty when it is
// sound. A driver is trusted no further than its frames can be checked.
std::string misfit(const v4l2_pix_format& pix, PixelFormat format) {
  const std::string size = std::to_string(pix.width) + "x" + std::to_string(pix.height);
  if (pix.width == 0 || pix.height == 0 || pix.width > max_frame_side ||
      pix.height > max_frame_side)
    return "a frame of " + size + " (each side 1 to " + std::to_string(max_frame_side) + ")";
  if (is_compressed(format)) return pix.sizeimage == 0 ? "an image size of 0 bytes" : "";
  if ((format == PixelFormat::yuyv || format == PixelFormat::uyvy) && pix.width % 2 != 0)
    return "an odd width, " + size + ", for " + to_string(format) + "'s pixel pairs";
  if (pix.bytesperline < std::uint64_t{pix.width} * bytes_per_pixel(format))
    return "lines of " + std::to_string(pix.bytesperline) + " bytes, shorter than " +
           std::to_string(pix.width) + " pixels of " + to_string(format);
  if (format == PixelFormat::y16 && pix.bytesperline % 2 != 0)
    return "lines of " + std::to_string(pix.bytesperline) + " bytes, which split a 16-bit pixel";
  if (pix.sizeimage < std::uint64_t{pix.bytesperline} * pix.height)
    return "an image size of " + std::to_string(pix.sizeimage) + " bytes, less than " +
           std::to_string(pix.height) + " lines of " + std::to_string(pix.bytesperline);
  return "";
}

}  // namespace

V4l2Camera::V4l2Camera(V4l2Io& io) : io_(io) {}

V4l2Camera::V4l2Camera(std::unique_ptr<V4l2Io> io) : owned_io_(std::move(io)), io_(*owned_io_) {}

std::vector<std::string> V4l2Camera::notes() const {
  std::vector<std::string> notes;
  if (sequence_unreliable_)
    notes.push_back("the driver never sets sequence numbers: drops are not countable");
  if (stamped_at_dequeue_)
    notes.push_back("timestamps are not CLOCK_MONOTONIC: stamped at dequeue");
  return notes;
}

V4l2Camera::~V4l2Camera() { close_device(); }

int V4l2Camera::xioctl(unsigned long request, void* argument) {
  return ioctl_retrying(io_, fd_, request, argument);
}

void V4l2Camera::configure(const CameraConfig& config) {
  close_device();
  requested_ = config;
  open_and_negotiate();
  map_buffers();
}

void V4l2Camera::open_and_negotiate() {
  const std::string& device = requested_.device;
  const auto fail = [&](const std::string& step) {
    const std::string reason = std::strerror(errno);
    close_device();
    throw std::runtime_error(device + ": " + step + ": " + reason);
  };
  fd_ = io_.open(device.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
  if (fd_ < 0) fail("cannot open");
  v4l2_capability capability{};
  if (xioctl(VIDIOC_QUERYCAP, &capability) < 0) fail("not a V4L2 device (VIDIOC_QUERYCAP)");
  const std::uint32_t caps = (capability.capabilities & V4L2_CAP_DEVICE_CAPS)
                                 ? capability.device_caps
                                 : capability.capabilities;
  const std::string card(reinterpret_cast<const char*>(capability.card));
  const std::string bus(reinterpret_cast<const char*>(capability.bus_info));
  identity_ =
      (card.empty() ? std::string(reinterpret_cast<const char*>(capability.driver)) : card) +
      " @ " + (bus.empty() ? device : bus);
  if (!(caps & V4L2_CAP_VIDEO_CAPTURE) || !(caps & V4L2_CAP_STREAMING)) {
    errno = ENOTSUP;
    fail("no video capture with streaming I/O");
  }
  v4l2_format format{};
  format.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  format.fmt.pix.width = static_cast<std::uint32_t>(requested_.width);
  format.fmt.pix.height = static_cast<std::uint32_t>(requested_.height);
  format.fmt.pix.pixelformat = fourcc_of(requested_.format);
  format.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(VIDIOC_S_FMT, &format) < 0) fail("VIDIOC_S_FMT");
  if (format.fmt.pix.pixelformat != fourcc_of(requested_.format)) {
    errno = EINVAL;
    fail("asked for " + to_string(requested_.format) + ", the driver offers " +
         fourcc_text(format.fmt.pix.pixelformat));
  }
  // Drivers adjust size, line length and image size: what they return is what they deliver.
  granted_ = requested_;
  granted_.width = static_cast<int>(format.fmt.pix.width);
  granted_.height = static_cast<int>(format.fmt.pix.height);
  bytes_per_line_ = format.fmt.pix.bytesperline;
  image_size_ = format.fmt.pix.sizeimage;
  if (const std::string wrong = misfit(format.fmt.pix, requested_.format); !wrong.empty()) {
    errno = EINVAL;
    fail("VIDIOC_S_FMT granted " + wrong);
  }
  v4l2_streamparm rate{};
  rate.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  rate.parm.capture.timeperframe = {1, static_cast<std::uint32_t>(requested_.fps)};
  // A device without a settable rate keeps its own; that is not an error.
  if (xioctl(VIDIOC_S_PARM, &rate) == 0 && rate.parm.capture.timeperframe.numerator > 0) {
    granted_.fps = static_cast<int>(rate.parm.capture.timeperframe.denominator /
                                    rate.parm.capture.timeperframe.numerator);
  }
  v4l2_requestbuffers request{};
  request.count = static_cast<std::uint32_t>(std::min(requested_.buffers, max_buffers));
  request.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  request.memory = V4L2_MEMORY_MMAP;
  if (xioctl(VIDIOC_REQBUFS, &request) < 0) fail("VIDIOC_REQBUFS");
  if (request.count < 2) {
    errno = ENOMEM;
    fail("the driver granted " + std::to_string(request.count) + " buffers, 2 are needed");
  }
  buffer_count_ = static_cast<int>(std::min<std::uint32_t>(request.count, max_buffers));
  granted_.buffers = buffer_count_;
}

void V4l2Camera::map_buffers() {
  for (int i = 0; i < buffer_count_; ++i) {
    v4l2_buffer buffer = mmap_buffer(i);
    if (xioctl(VIDIOC_QUERYBUF, &buffer) < 0) {
      throw std::runtime_error(requested_.device + ": VIDIOC_QUERYBUF: " + std::strerror(errno));
    }
    if (buffer.length < image_size_) {
      throw std::runtime_error(requested_.device + ": VIDIOC_QUERYBUF: buffer " +
                               std::to_string(i) + " holds " + std::to_string(buffer.length) +
                               " bytes, less than an image of " + std::to_string(image_size_));
    }
    void* address = io_.mmap(buffer.length, fd_, static_cast<off_t>(buffer.m.offset));
    if (address == MAP_FAILED) {
      throw std::runtime_error(requested_.device + ": mmap: " + std::strerror(errno));
    }
    mappings_[static_cast<std::size_t>(i)] = {address, buffer.length};
  }
}

void V4l2Camera::queue_all() {
  for (int i = 0; i < buffer_count_; ++i) {
    v4l2_buffer buffer = mmap_buffer(i);
    if (xioctl(VIDIOC_QBUF, &buffer) < 0) {
      throw std::runtime_error(requested_.device + ": VIDIOC_QBUF: " + std::strerror(errno));
    }
  }
}

void V4l2Camera::start() {
  queue_all();
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(VIDIOC_STREAMON, &type) < 0) {
    throw std::runtime_error(requested_.device + ": VIDIOC_STREAMON: " + std::strerror(errno));
  }
  streaming_ = true;
  first_frame_ = true;
}

NextStatus V4l2Camera::next(std::int64_t deadline_ns, CameraFrame& frame) {
  if (lost_ && !try_reopen(rt::monotonic_ns())) return NextStatus::lost;
  while (true) {
    const std::int64_t now = rt::monotonic_ns();
    if (now >= deadline_ns) {
      ++counters_.timed_out;
      return NextStatus::timeout;
    }
    const int ready = io_.poll(fd_, static_cast<int>((deadline_ns - now + 999'999) / 1'000'000));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) return lose_device(now);
    if (ready == 0) {
      ++counters_.timed_out;
      return NextStatus::timeout;
    }
    v4l2_buffer buffer = mmap_buffer();
    if (xioctl(VIDIOC_DQBUF, &buffer) < 0) {
      if (errno == EAGAIN) continue;  // woken without a finished buffer: normal
      if (errno == EIO) {
        ++counters_.errored;
        continue;
      }
      return lose_device(now);
    }
    // A bad frame still used up its sequence number: account first, so it is not counted twice.
    account(buffer.sequence);
    const bool broken = (buffer.flags & V4L2_BUF_FLAG_ERROR) != 0;
    const bool short_frame =
        is_compressed(granted_.format) ? buffer.bytesused == 0 : buffer.bytesused < image_size_;
    const bool foreign = buffer.index >= static_cast<std::uint32_t>(buffer_count_);
    // A driver claiming more bytes than the buffer holds would send a reader past its end.
    const bool overfull = !foreign && buffer.bytesused > mappings_[buffer.index].length;
    if (broken || short_frame || foreign || overfull) {
      ++counters_.dropped;
      xioctl(VIDIOC_QBUF, &buffer);
      continue;
    }
    const bool monotonic =
        (buffer.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
    if (!monotonic) stamped_at_dequeue_ = true;
    frame.timestamp_ns = monotonic
                             ? static_cast<std::int64_t>(buffer.timestamp.tv_sec) * 1'000'000'000 +
                                   static_cast<std::int64_t>(buffer.timestamp.tv_usec) * 1000
                             : rt::monotonic_ns();
    frame.sequence = sequence_unreliable_ ? local_sequence_ : buffer.sequence - first_sequence_;
    frame.data = static_cast<const std::uint8_t*>(mappings_[buffer.index].address);
    frame.bytes = buffer.bytesused;
    frame.width = granted_.width;
    frame.height = granted_.height;
    frame.stride = bytes_per_line_;
    frame.format = granted_.format;
    frame.slot = static_cast<int>(buffer.index);
    frame.flags = (monotonic ? 0 : frame_flags::stamped_at_dequeue) |
                  (gap_since(counters_, dropped_at_delivery_) ? frame_flags::after_gap : 0);
    ++counters_.delivered;
    return NextStatus::frame;
  }
}

// Sequence numbers count from the stream's first frame; a jump is frames the driver dropped.
// Some drivers leave sequence at 0: then frames are numbered here and drops cannot be seen.
void V4l2Camera::account(std::uint32_t sequence) {
  if (first_frame_) {
    first_frame_ = false;
    first_sequence_ = last_sequence_ = sequence;
    local_sequence_ = 0;
    return;
  }
  ++local_sequence_;
  // A working driver never repeats a sequence number.
  if (sequence == last_sequence_) {
    sequence_unreliable_ = true;
    return;
  }
  if (sequence > last_sequence_ && !sequence_unreliable_) {
    counters_.dropped += sequence - last_sequence_ - 1;
  }
  last_sequence_ = sequence;
}

void V4l2Camera::release(const CameraFrame& frame) {
  if (lost_ || frame.slot < 0) return;
  v4l2_buffer buffer = mmap_buffer(frame.slot);
  if (xioctl(VIDIOC_QBUF, &buffer) < 0) lose_device(rt::monotonic_ns());
}

NextStatus V4l2Camera::lose_device(std::int64_t now_ns) {
  ++counters_.errored;
  close_device();
  lost_ = true;
  backoff_ns_ = first_backoff_ns;
  retry_at_ns_ = now_ns + backoff_ns_;
  return NextStatus::lost;
}

// One attempt per call once the back-off has passed, so a missing device never blocks the loop.
bool V4l2Camera::try_reopen(std::int64_t now_ns) {
  if (now_ns < retry_at_ns_) return false;
  try {
    open_and_negotiate();
    map_buffers();
    start();
  } catch (const std::runtime_error&) {
    close_device();
    backoff_ns_ = std::min(2 * backoff_ns_, last_backoff_ns);
    retry_at_ns_ = now_ns + backoff_ns_;
    return false;
  }
  lost_ = false;
  ++counters_.reopened;
  return true;
}

void V4l2Camera::close_device() {
  if (fd_ < 0) return;
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    xioctl(VIDIOC_STREAMOFF, &type);
    streaming_ = false;
  }
  for (Mapping& mapping : mappings_) {
    if (mapping.address != nullptr) io_.munmap(mapping.address, mapping.length);
    mapping = {};
  }
  v4l2_requestbuffers none{};
  none.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  none.memory = V4L2_MEMORY_MMAP;
  xioctl(VIDIOC_REQBUFS, &none);
  io_.close(fd_);
  fd_ = -1;
}

void V4l2Camera::stop() { close_device(); }

}  // namespace rgbt::drivers
