// Reading (mmap) and writing the raw frame container.
#include "drivers/camera/raw_container.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>

#include "drivers/camera/pixel_format.h"

namespace rgbt::drivers {
namespace {

constexpr std::array<char, 8> magic = {'R', 'G', 'B', 'T', 'R', 'A', 'W', '\0'};
constexpr std::uint32_t version = 1;
constexpr std::size_t header_bytes = 64;
constexpr std::uint32_t flag_timestamps = 1;
constexpr std::uint64_t count_unfinished = std::numeric_limits<std::uint64_t>::max();

// Header fields, at these byte offsets, all little-endian.
enum Offset : std::size_t {
  at_version = 8,
  at_header_bytes = 12,
  at_width = 16,
  at_height = 20,
  at_stride = 24,
  at_fourcc = 28,
  at_frame_bytes = 32,
  at_count = 40,
  at_flags = 48,
  at_fps_millihertz = 52,
};

template <typename T>
T read_le(const std::uint8_t* bytes) {
  T value = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) value |= static_cast<T>(T{bytes[i]} << (8 * i));
  return value;
}

template <typename T>
void write_le(std::uint8_t* bytes, T value) {
  for (std::size_t i = 0; i < sizeof(T); ++i)
    bytes[i] = static_cast<std::uint8_t>(value >> (8 * i));
}

// Each record: an optional 8-byte timestamp, then the frame, padded to a multiple of 8 bytes.
std::size_t record_bytes(std::size_t frame_bytes, bool with_timestamps) {
  return ((with_timestamps ? 8 : 0) + frame_bytes + 7) / 8 * 8;
}

std::string system_error(const std::string& what) { return what + ": " + std::strerror(errno); }

}  // namespace

RawContainer::RawContainer(const std::filesystem::path& file) : name_(file.string()) {
  const int fd = ::open(name_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw std::runtime_error(system_error(name_ + ": cannot open the raw container"));
  struct stat status {};
  if (::fstat(fd, &status) != 0 || !S_ISREG(status.st_mode)) {
    ::close(fd);
    throw std::runtime_error(name_ + ": not a regular file");
  }
  map_bytes_ = static_cast<std::size_t>(status.st_size);
  if (map_bytes_ < header_bytes) {
    ::close(fd);
    throw std::runtime_error(name_ + ": truncated header (" + std::to_string(map_bytes_) +
                             " bytes, the header alone is " + std::to_string(header_bytes) + ")");
  }
  void* map = ::mmap(nullptr, map_bytes_, PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (map == MAP_FAILED) throw std::runtime_error(system_error(name_ + ": mmap"));
  map_ = static_cast<const std::uint8_t*>(map);
  ::madvise(map, map_bytes_, MADV_SEQUENTIAL);
  try {
    read_header();
  } catch (...) {
    ::munmap(map, map_bytes_);
    throw;
  }
}

void RawContainer::read_header() {
  const auto fail = [this](const std::string& why) {
    throw std::runtime_error(name_ + ": " + why);
  };
  if (std::memcmp(map_, magic.data(), magic.size()) != 0)
    fail("not a raw frame container (wrong magic; expected \"RGBTRAW\")");
  if (const auto v = read_le<std::uint32_t>(map_ + at_version); v != version)
    fail("container version " + std::to_string(v) + ", this build reads version 1");
  const auto header = read_le<std::uint32_t>(map_ + at_header_bytes);
  // Records start 8-byte aligned, so a 16-bit frame is read in place without a misaligned load.
  if (header < header_bytes || header > map_bytes_ || header % 8 != 0)
    fail("bad header size " + std::to_string(header) + " (byte 12): at least " +
         std::to_string(header_bytes) + ", a multiple of 8, within the file's " +
         std::to_string(map_bytes_) + " bytes");
  const auto fourcc = read_le<std::uint32_t>(map_ + at_fourcc);
  const std::optional<PixelFormat> format = pixel_format_of(fourcc);
  if (!format || *format == PixelFormat::mjpeg)
    fail("pixel format \"" + fourcc_text(fourcc) + "\" is not a fixed-size raw format");
  const auto width = read_le<std::uint32_t>(map_ + at_width);
  const auto height = read_le<std::uint32_t>(map_ + at_height);
  if (width == 0 || height == 0 || width > max_frame_side || height > max_frame_side)
    fail("bad frame size " + std::to_string(width) + "x" + std::to_string(height) +
         " (bytes 16 and 20): each side 1 to " + std::to_string(max_frame_side));
  layout_.format = *format;
  layout_.width = static_cast<int>(width);
  layout_.height = static_cast<int>(height);
  layout_.stride = read_le<std::uint32_t>(map_ + at_stride);
  if (layout_.stride < width * bytes_per_pixel(*format))
    fail("line stride " + std::to_string(layout_.stride) + " is shorter than a line");
  const bool pairs = *format == PixelFormat::yuyv || *format == PixelFormat::uyvy;
  if (pairs && width % 2 != 0)
    fail(to_string(*format) + " shares chroma between pixel pairs: width " + std::to_string(width) +
         " is odd");
  if (*format == PixelFormat::y16 && layout_.stride % 2 != 0)
    fail("line stride " + std::to_string(layout_.stride) + " splits a 16-bit pixel");
  // A frame is handed on as a V4L2 buffer is, whose size is 32-bit.
  if (layout_.frame_bytes() > std::numeric_limits<std::uint32_t>::max())
    fail("frame size " + std::to_string(layout_.frame_bytes()) +
         " (stride × height) exceeds 4 GiB");
  if (read_le<std::uint64_t>(map_ + at_frame_bytes) != layout_.frame_bytes())
    fail("frame size in the header disagrees with stride × height");
  has_timestamps_ = (read_le<std::uint32_t>(map_ + at_flags) & flag_timestamps) != 0;
  nominal_fps_ = read_le<std::uint32_t>(map_ + at_fps_millihertz) / 1000.0;
  record_bytes_ = record_bytes(layout_.frame_bytes(), has_timestamps_);
  records_ = map_ + header;
  // The count is compared with the records the file holds, never multiplied: a count near 2^64
  // would wrap the product to something small.
  const std::size_t whole_records = (map_bytes_ - header) / record_bytes_;
  const auto count = read_le<std::uint64_t>(map_ + at_count);
  unfinished_ = count == count_unfinished;
  if (!unfinished_ && count > whole_records) {
    fail("truncated: frame " + std::to_string(whole_records + 1) + " of " + std::to_string(count) +
         " is cut short (the file ends at byte " + std::to_string(map_bytes_) +
         "; the frame count is at byte 40)");
  }
  frames_ = unfinished_ ? whole_records : static_cast<std::size_t>(count);
  for (std::size_t k = 0; has_timestamps_ && k < frames_; ++k) {
    const std::int64_t stamp = timestamp_ns(k);
    if (stamp < 0 || stamp > max_timestamp_ns)
      fail("frame " + std::to_string(k + 1) + ": timestamp " + std::to_string(stamp) +
           " ns is outside 0 to 2^60 ns");
    if (k > 0 && stamp < timestamp_ns(k - 1))
      fail("frame " + std::to_string(k + 1) + ": timestamp runs backwards");
  }
}

RawContainer::~RawContainer() { ::munmap(const_cast<std::uint8_t*>(map_), map_bytes_); }

const std::uint8_t* RawContainer::frame(std::size_t k) const {
  return records_ + k * record_bytes_ + (has_timestamps_ ? 8 : 0);
}

std::int64_t RawContainer::timestamp_ns(std::size_t k) const {
  return static_cast<std::int64_t>(read_le<std::uint64_t>(records_ + k * record_bytes_));
}

void RawContainer::forget_through(std::size_t k) const {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  const std::size_t end = static_cast<std::size_t>(records_ - map_) + (k + 1) * record_bytes_;
  ::madvise(const_cast<std::uint8_t*>(map_), end / page * page, MADV_DONTNEED);
}

RawContainerWriter::RawContainerWriter(const std::filesystem::path& file, const FrameLayout& layout,
                                       bool with_timestamps, double nominal_fps)
    : name_(file.string()), layout_(layout), with_timestamps_(with_timestamps) {
  if (layout.format == PixelFormat::mjpeg)
    throw std::runtime_error(name_ + ": MJPEG frames vary in size; the container holds raw frames");
  file_ = std::fopen(name_.c_str(), "wb");
  if (file_ == nullptr) throw std::runtime_error(system_error(name_ + ": cannot create"));
  std::array<std::uint8_t, header_bytes> header{};
  std::memcpy(header.data(), magic.data(), magic.size());
  write_le<std::uint32_t>(header.data() + at_version, version);
  write_le<std::uint32_t>(header.data() + at_header_bytes, header_bytes);
  write_le<std::uint32_t>(header.data() + at_width, static_cast<std::uint32_t>(layout.width));
  write_le<std::uint32_t>(header.data() + at_height, static_cast<std::uint32_t>(layout.height));
  write_le<std::uint32_t>(header.data() + at_stride, layout.stride);
  write_le<std::uint32_t>(header.data() + at_fourcc, fourcc_of(layout.format));
  write_le<std::uint64_t>(header.data() + at_frame_bytes, layout.frame_bytes());
  write_le<std::uint64_t>(header.data() + at_count, count_unfinished);
  write_le<std::uint32_t>(header.data() + at_flags, with_timestamps ? flag_timestamps : 0);
  write_le<std::uint32_t>(header.data() + at_fps_millihertz,
                          static_cast<std::uint32_t>(std::lround(nominal_fps * 1000.0)));
  write_all(header.data(), header.size());
}

RawContainerWriter::~RawContainerWriter() {
  if (file_ != nullptr) std::fclose(file_);  // left unfinished: readers take the whole frames
}

void RawContainerWriter::write_all(const void* bytes, std::size_t count) {
  if (std::fwrite(bytes, 1, count, file_) != count)
    throw std::runtime_error(
        system_error(name_ + ": write failed at frame " + std::to_string(frames_ + 1)));
}

void RawContainerWriter::append(const std::uint8_t* pixels, std::int64_t timestamp_ns) {
  std::array<std::uint8_t, 8> stamp{};
  if (with_timestamps_) {
    write_le<std::uint64_t>(stamp.data(), static_cast<std::uint64_t>(timestamp_ns));
    write_all(stamp.data(), stamp.size());
  }
  write_all(pixels, layout_.frame_bytes());
  const std::size_t padding = record_bytes(layout_.frame_bytes(), with_timestamps_) -
                              layout_.frame_bytes() - (with_timestamps_ ? 8 : 0);
  const std::array<std::uint8_t, 8> zeros{};
  write_all(zeros.data(), padding);
  ++frames_;
}

void RawContainerWriter::finish() {
  std::array<std::uint8_t, 8> count{};
  write_le<std::uint64_t>(count.data(), frames_);
  if (std::fflush(file_) != 0 || std::fseek(file_, at_count, SEEK_SET) != 0)
    throw std::runtime_error(system_error(name_ + ": cannot finish"));
  write_all(count.data(), count.size());
  const bool flushed = std::fflush(file_) == 0 && ::fsync(::fileno(file_)) == 0;
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!flushed || !closed) throw std::runtime_error(system_error(name_ + ": cannot finish"));
}

}  // namespace rgbt::drivers
