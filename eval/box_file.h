// Reads box files: ground truth, tracker results and VOT reset-protocol trajectories.
#pragma once

#include <filesystem>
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

// Rows of 4 numbers are x,y,w,h used as written; rows of 8 are polygon corners, reduced to the
// rounded axis-aligned box the toolkits use. Numbers are separated by commas, spaces or tabs.
// Blank lines are allowed only at the end of the file.
std::vector<ResultRow> read_result_rows(const std::filesystem::path& file);

// A file of boxes only (a special code is an error naming the line).
std::vector<Box> read_boxes(const std::filesystem::path& file);

// Ground truth written as corners x1 y1 x2 y2 (GTOT): width = x2 - x1, height = y2 - y1.
std::vector<Box> read_corner_boxes(const std::filesystem::path& file);

bool is_trajectory(const std::vector<ResultRow>& rows);

// Writes one "x,y,w,h" line per box, atomically: a temporary file renamed over the target.
void write_boxes(const std::filesystem::path& file, const std::vector<Box>& boxes);
void write_result_rows(const std::filesystem::path& file, const std::vector<ResultRow>& rows);

}  // namespace rgbt::eval
