// A capture session's folder as its readers and writers judge it: whether this software wrote
// it, which frames are complete, what an interruption left past them, the writers' lock, and the
// explicit repair (docs/sessions.md).
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>
namespace rgbt::rig {

// The text files that hold one line per frame; a frame is complete when its line is in all of
// them and both its images are in place.
inline constexpr std::array<const char*, 6> session_text_files = {
    "visible/timestamps.txt", "infrared/timestamps.txt",
    "turntable.txt",          "visible.txt",
    "infrared.txt",           "tracker.txt"};
// tracker.txt (the tracker's confidence and modality weights, `c,r_visible,r_infrared`) came
// after the first sessions: a session recorded without it reads as the other five say.
inline constexpr std::size_t tracker_record = 5;

// The first line of every session.yaml this software writes: what marks a folder as a session.
inline constexpr const char* session_yaml_header =
    "# rgbt-rig capture session (RGBT234 layout; docs/sessions.md)";

// session.yaml is there and opens with the header above.
bool is_session(const std::filesystem::path& folder);

struct SessionContents {
  std::size_t complete = 0;
  std::array<std::size_t, session_text_files.size()> whole_lines{};
  std::array<bool, session_text_files.size()> torn{};  // a last line without its newline
  bool has_tracker_record = true;                      // tracker.txt is there
  std::vector<std::filesystem::path> past_images;      // images and temporaries past `complete`

  // Whether text file `index` is part of this session (tracker.txt may predate it).
  bool holds(std::size_t index) const { return index != tracker_record || has_tracker_record; }
  bool interrupted() const;
  // What lies past the complete frames, in words: "1 line of turntable.txt, 00147v.png".
  std::string left_out() const;
};

// Reads a session without writing to it. Throws base::InputError naming the file (and line)
// for what an interrupted capture cannot leave: a missing text file, a CRLF line ending, an
// empty line, an image missing below a complete line, a file in visible/ or infrared/ that is
// no frame of a session.
SessionContents read_session(const std::filesystem::path& folder);

// For readers (replay, track, eval): a session's complete frames, with a note on stderr naming
// what an interruption left past them. Writes nothing.
std::size_t complete_frames(const std::filesystem::path& session, const std::string& reader);

// The configuration a session's last segment recorded, as text, and where it came from for
// errors ("SESSION/session.yaml: segment 2's configuration"); throws base::InputError naming
// session.yaml when it holds none.
struct RecordedConfiguration {
  std::string text;
  std::string where;
  bool segments_differ = false;  // an earlier segment ran on another configuration
};
RecordedConfiguration recorded_configuration(const std::filesystem::path& session);

// Held by whoever writes a session (capture, repair) for as long as it writes: an exclusive
// flock on SESSION/.capture.lock, which holds the holder's pid. A second writer is refused.
class SessionLock {
 public:
  explicit SessionLock(const std::filesystem::path& folder);
  ~SessionLock();
  SessionLock(const SessionLock&) = delete;
  SessionLock& operator=(const SessionLock&) = delete;

 private:
  int fd_ = -1;
};

// Trims every text file to the complete frames and removes the images past them, saying what
// it removed; refuses (read_session) what it cannot explain, before changing anything.
std::string repair_session(const std::filesystem::path& folder);

}  // namespace rgbt::rig
