// Reads box files: ground truth, tracker results and VOT reset-protocol trajectories.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "tracker/box.h"

namespace rgbt::eval {

// One row of a result file. Plain results only hold boxes; a VOT trajectory also holds the
// protocol's codes: 1 = the tracker was initialised, 2 = it failed, 0 = frame skipped.
struct ResultRow {
  enum class Kind { box, initialised, failure, skipped };
  Kind kind = Kind::box;
  Box box;
};

// Whether a row's width and height may be negative: only LasHeR gives them a meaning (an absent
// target in its ground truth; in results, a row its toolkit replaces by the one before).
enum class Sizes { non_negative, any };

// Rows of 4 numbers are x,y,w,h used as written; rows of 8 are polygon corners, reduced to the
// rounded axis-aligned box the toolkits use. Numbers are decimal, separated by commas, spaces or
// tabs; NaN is a frame without a box, which the metrics score as a miss, as the toolkits do.
// Hex, inf and numbers beyond a double's range are errors naming the line, as is a negative
// size unless `sizes` allows it. A leading UTF-8 byte-order mark is skipped. Blank lines are
// allowed only at the end of the file. A nonzero `first_rows` reads no line past that many rows:
// what an interrupted capture left after its complete frames (a torn last line) is not read.
std::vector<ResultRow> read_result_rows(const std::filesystem::path& file,
                                        Sizes sizes = Sizes::non_negative,
                                        std::size_t first_rows = 0);

// A file of boxes only (a special code is an error naming the line); `first_rows` as above.
std::vector<Box> read_boxes(const std::filesystem::path& file, Sizes sizes = Sizes::non_negative,
                            std::size_t first_rows = 0);

// Ground truth in the x,y,w,h layout: a frame whose box has a width or height of 0 or below, or a
// NaN, is one without the target (LasHeR's convention, so 0,0,0,0 too), held as absent_target().
std::vector<Box> read_truth_boxes(const std::filesystem::path& file, std::size_t first_rows = 0);

// A tracker's confidences, one number in [0, 1] per line, blank lines only at the end; anything
// else is an error naming the line.
std::vector<double> read_confidences(const std::filesystem::path& file);
void write_confidences(const std::filesystem::path& file, const std::vector<double>& confidence);

// Ground truth written as corners x1 y1 x2 y2 (GTOT): width = x2 - x1, height = y2 - y1; a
// corner pair out of order is an error naming the line, a row of zeros or NaN is an absent target.
std::vector<Box> read_corner_boxes(const std::filesystem::path& file);

// A Windows editor's UTF-8 byte-order mark at the start of a text file is no part of its first
// line.
void drop_byte_order_mark(std::string& first_line);

bool is_trajectory(const std::vector<ResultRow>& rows);

// Writes one "x,y,w,h" line per box, atomically: a temporary file renamed over the target.
void write_boxes(const std::filesystem::path& file, const std::vector<Box>& boxes);
void write_result_rows(const std::filesystem::path& file, const std::vector<ResultRow>& rows);

}  // namespace rgbt::eval
