// Judging a capture session's folder from its files alone, the writers' lock, and the repair.
#include "rig/session_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <set>
#include <stdexcept>
#include <string_view>

#include "base/atomic_file.h"
#include "base/image_folder.h"
#include "base/input_error.h"
#include "drivers/camera/recorded_frames.h"
#include "tracker/track_state.h"

namespace rgbt::rig {
namespace fs = std::filesystem;
namespace {

std::string file_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in)
    throw base::InputError(file, 0,
                           "missing: every capture writes it, so what this session holds cannot "
                           "be told; restore it (nothing was changed)");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct LineCount {
  std::size_t whole = 0;
  bool torn = false;
};

template <typename Number>
bool parses_as(std::string_view line) {
  Number value{};
  const auto [stop, error] = std::from_chars(line.data(), line.data() + line.size(), value);
  return error == std::errc{} && stop == line.data() + line.size();
}

// Three numbers apart by commas, as tracker.txt's lines are, then the tracker's state where the
// capture recorded one (sessions from before the states have none).
bool holds_tracker_line(std::string_view line) {
  for (int field = 0; field < 3; ++field) {
    const std::size_t comma = line.find(',');
    if (comma == std::string_view::npos && field < 2) return false;
    if (!parses_as<double>(line.substr(0, comma))) return false;
    line.remove_prefix(comma == std::string_view::npos ? line.size() : comma + 1);
    if (field == 2 && comma == std::string_view::npos) return true;
  }
  return track_state_from_name(line).has_value();
}

// Whether a whole line of text file `index` (session_text_files) is what a capture writes there:
// nanoseconds, degrees, the tracker's three numbers; the boxes are judged by the ground-truth
// reader.
bool holds_value(std::size_t index, std::string_view line) {
  if (index <= 1) return parses_as<std::int64_t>(line);
  if (index == 2) return parses_as<double>(line);
  return index == tracker_record ? holds_tracker_line(line) : true;
}

const char* what_is_written(std::size_t index) {
  return index <= 1   ? "(nanoseconds)"
         : index == 2 ? "(degrees)"
                      : "(confidence,r_visible,r_infrared[,state])";
}

// A capture writes LF-terminated, non-empty lines; only the last may lack its newline (a write
// cut short). Anything else was done to the file afterwards and is refused, not guessed at.
LineCount count_lines(const fs::path& folder, std::size_t index) {
  const fs::path file = folder / session_text_files[index];
  const std::string text = file_text(file);
  LineCount count;
  std::size_t start = 0;
  for (std::size_t end = 0; (end = text.find('\n', start)) != std::string::npos; start = end + 1) {
    const int line = static_cast<int>(count.whole) + 1;
    if (end == start) throw base::InputError(file, line, "empty line: no capture writes one");
    if (text[end - 1] == '\r')
      throw base::InputError(file, line,
                             "CRLF line ending: the file was converted after capture (dos2unix "
                             "converts it back); nothing was changed");
    const std::string_view text_line(text.data() + start, end - start);
    if (!holds_value(index, text_line))
      throw base::InputError(file, line,
                             "\"" + std::string(text_line) + "\" is not what a capture writes " +
                                 what_is_written(index) + "; nothing was changed");
    ++count.whole;
  }
  count.torn = start < text.size();
  return count;
}

// The frame number of an image named as a capture names it (00042v.png), 0 for any other name.
std::uint64_t frame_number(const std::string& name, const char* suffix) {
  const std::size_t digits = name.find_first_not_of("0123456789");
  if (digits == 0 || digits > 18 || digits == std::string::npos) return 0;
  const std::uint64_t number = std::stoull(name.substr(0, digits));
  return number > 0 && base::rgbt234_image_name(number, suffix) == name ? number : 0;
}

struct BandImages {
  std::set<std::uint64_t> numbers;
  std::vector<fs::path> temporaries;  // .partial-… left by a writer cut short
};

BandImages band_images(const fs::path& folder, const char* suffix) {
  if (!fs::is_directory(folder))
    throw base::InputError(folder, 0, "missing: a session holds visible/ and infrared/");
  BandImages images;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (name.starts_with(".partial-")) {
      images.temporaries.push_back(entry.path());
    } else if (const std::uint64_t n = frame_number(name, suffix);
               n > 0 && entry.is_regular_file()) {
      images.numbers.insert(n);
    } else if (name != drivers::timestamps_file_name && !name.starts_with(".")) {
      throw base::InputError(entry.path(), 0,
                             "not a frame of a capture session; move it out (nothing was changed)");
    }
  }
  return images;
}

constexpr std::size_t images_named = 4;  // past that, the left-out images are counted

}  // namespace

bool is_session(const fs::path& folder) {
  std::ifstream in(folder / "session.yaml");
  std::string first;
  return std::getline(in, first) && first == session_yaml_header;
}

bool SessionContents::interrupted() const {
  if (!past_images.empty()) return true;
  for (std::size_t i = 0; i < whole_lines.size(); ++i)
    if (holds(i) && (whole_lines[i] > complete || torn[i])) return true;
  return false;
}

std::string SessionContents::left_out() const {
  std::vector<std::string> parts;
  for (std::size_t i = 0; i < whole_lines.size(); ++i) {
    if (!holds(i)) continue;
    const std::size_t past = whole_lines[i] - complete;
    if (past > 0)
      parts.push_back(std::to_string(past) + (past == 1 ? " line of " : " lines of ") +
                      session_text_files[i]);
    if (torn[i]) parts.push_back(std::string("a torn line of ") + session_text_files[i]);
  }
  for (std::size_t k = 0; k < past_images.size() && k < images_named; ++k)
    parts.push_back(past_images[k].parent_path().filename().string() + "/" +
                    past_images[k].filename().string());
  if (past_images.size() > images_named)
    parts.push_back(std::to_string(past_images.size() - images_named) + " more images");
  std::string text;
  for (const std::string& part : parts) text += (text.empty() ? "" : ", ") + part;
  return text;
}

SessionContents read_session(const fs::path& folder) {
  SessionContents contents;
  contents.complete = SIZE_MAX;
  contents.has_tracker_record = fs::exists(folder / session_text_files[tracker_record]);
  for (std::size_t i = 0; i < session_text_files.size(); ++i) {
    if (!contents.holds(i)) continue;
    const LineCount count = count_lines(folder, i);
    contents.whole_lines[i] = count.whole;
    contents.torn[i] = count.torn;
    contents.complete = std::min(contents.complete, count.whole);
  }
  for (const auto& [band, suffix] : {std::pair{"visible", "v"}, std::pair{"infrared", "i"}}) {
    BandImages images = band_images(folder / band, suffix);
    for (std::uint64_t k = 1; k <= contents.complete; ++k) {
      if (!images.numbers.contains(k))
        throw base::InputError(
            folder / band / base::rgbt234_image_name(k, suffix), 0,
            "missing, though frame " + std::to_string(k) + " has its lines; nothing was changed");
    }
    for (auto n = images.numbers.upper_bound(contents.complete); n != images.numbers.end(); ++n)
      contents.past_images.push_back(folder / band / base::rgbt234_image_name(*n, suffix));
    contents.past_images.insert(contents.past_images.end(), images.temporaries.begin(),
                                images.temporaries.end());
  }
  return contents;
}

SessionLock::SessionLock(const fs::path& folder) {
  const fs::path file = folder / ".capture.lock";
  fd_ = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error(file.string() + ": cannot open: " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int error = errno;
    char holder[16] = {};
    const ssize_t read = ::pread(fd_, holder, sizeof holder - 1, 0);
    ::close(fd_);
    if (error != EWOULDBLOCK)
      throw std::runtime_error(file.string() + ": cannot lock: " + std::strerror(error));
    const long pid = read > 0 ? std::strtol(holder, nullptr, 10) : 0;
    throw std::runtime_error(folder.string() + ": another rgbt-rig" +
                             (pid > 0 ? " (pid " + std::to_string(pid) + ")" : "") +
                             " is writing this session; nothing was written");
  }
  // Fixed width, written in place: the holder's pid names it when a second writer is refused.
  char pid[16];
  const int length = std::snprintf(pid, sizeof pid, "%10d\n", static_cast<int>(::getpid()));
  if (::pwrite(fd_, pid, static_cast<std::size_t>(length), 0) != length) {
    const int error = errno;
    ::close(fd_);
    throw std::runtime_error(file.string() + ": cannot write: " + std::strerror(error));
  }
}

SessionLock::~SessionLock() { ::close(fd_); }

std::size_t complete_frames(const fs::path& session, const std::string& reader) {
  const SessionContents contents = read_session(session);
  if (contents.interrupted())
    std::cerr << "note: " << session.string() << " was interrupted: " << reader << " takes its "
              << contents.complete << " complete frames and leaves out " << contents.left_out()
              << " (`rgbt-rig session repair` removes them)\n";
  return contents.complete;
}

RecordedConfiguration recorded_configuration(const fs::path& session) {
  const fs::path file = session / "session.yaml";
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw base::InputError(file, e.mark.line + 1, e.msg);
  }
  const YAML::Node segments = root["segments"];
  // A session written before segments existed is its own only segment.
  const std::size_t count = segments.IsSequence() ? segments.size() : 1;
  const YAML::Node last = segments.IsSequence() && count > 0 ? segments[count - 1] : root;
  if (!last["configuration"] || !last["configuration"].IsScalar())
    throw base::InputError(file, 0,
                           "segment " + std::to_string(count) +
                               " holds no configuration: replay it with --config FILE");
  RecordedConfiguration recorded;
  recorded.text = last["configuration"].as<std::string>();
  recorded.where = file.string() + ": segment " + std::to_string(count) + "'s configuration";
  // An earlier segment without a configuration as text ran on one this cannot compare: another.
  for (std::size_t i = 0; i + 1 < count; ++i) {
    const YAML::Node earlier = segments[i]["configuration"];
    if (!earlier || !earlier.IsScalar() || earlier.as<std::string>() != recorded.text)
      recorded.segments_differ = true;
  }
  return recorded;
}

std::string repair_session(const fs::path& folder) {
  if (!is_session(folder))
    throw base::InputError(folder / "session.yaml", 0,
                           "not a capture session of rgbt-rig: only those are repaired");
  const SessionLock lock(folder);
  const SessionContents contents = read_session(folder);
  const std::string kept = std::to_string(contents.complete) + " complete frames";
  if (!contents.interrupted()) return folder.string() + ": " + kept + ", nothing to repair";
  // Lines first, each file replaced whole: a repair cut short leaves a session it can finish.
  for (std::size_t i = 0; i < session_text_files.size(); ++i) {
    if (!contents.holds(i) || (contents.whole_lines[i] == contents.complete && !contents.torn[i]))
      continue;
    const fs::path file = folder / session_text_files[i];
    const std::string text = file_text(file);
    std::size_t end = 0;
    for (std::size_t k = 0; k < contents.complete; ++k) end = text.find('\n', end) + 1;
    base::write_file_atomically(file, text.substr(0, end));
  }
  for (const fs::path& image : contents.past_images) fs::remove(image);
  return folder.string() + ": kept " + kept + "; removed " + contents.left_out();
}

}  // namespace rgbt::rig
