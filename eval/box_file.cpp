// Reads and writes the benchmarks' box files, with errors that name the file and the line.
#include "eval/box_file.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "base/atomic_file.h"
#include "base/input_error.h"

namespace rgbt::eval {
namespace {

bool is_blank(const std::string& line) {
  return std::all_of(line.begin(), line.end(),
                     [](char c) { return std::isspace(static_cast<unsigned char>(c)); });
}

std::vector<double> parse_numbers(const std::filesystem::path& file, int line_number,
                                  const std::string& line) {
  std::vector<double> numbers;
  const char* cursor = line.c_str();
  while (true) {
    while (*cursor == ' ' || *cursor == '\t' || *cursor == '\r') ++cursor;
    if (*cursor == '\0' || *cursor == '\n') break;
    char* end = nullptr;
    const double value = std::strtod(cursor, &end);
    if (end == cursor) {
      throw base::InputError(file, line_number,
                             "unparseable row \"" + line + "\": expected numbers");
    }
    numbers.push_back(value);
    cursor = end;
    while (*cursor == ' ' || *cursor == '\t' || *cursor == '\r') ++cursor;
    if (*cursor == ',') ++cursor;
  }
  return numbers;
}

// The toolkits reduce a polygon to the rounded axis-aligned box that holds its corners.
Box box_from_corners(const std::vector<double>& n) {
  const double left = std::min({n[0], n[2], n[4], n[6]});
  const double right = std::max({n[0], n[2], n[4], n[6]});
  const double top = std::min({n[1], n[3], n[5], n[7]});
  const double bottom = std::max({n[1], n[3], n[5], n[7]});
  return Box{std::round(left), std::round(top), std::round(right - left), std::round(bottom - top)};
}

ResultRow row_from_numbers(const std::filesystem::path& file, int line_number,
                           const std::vector<double>& n) {
  switch (n.size()) {
    case 1:
      if (n[0] == 0.0) return {ResultRow::Kind::skipped, {}};
      if (n[0] == 1.0) return {ResultRow::Kind::initialised, {}};
      if (n[0] == 2.0) return {ResultRow::Kind::failure, {}};
      throw base::InputError(
          file, line_number,
          "a single number must be a VOT code 0, 1 or 2, got " + std::to_string(n[0]));
    case 4:
      return {ResultRow::Kind::box, Box{n[0], n[1], n[2], n[3]}};
    case 8:
      return {ResultRow::Kind::box, box_from_corners(n)};
    default:
      throw base::InputError(
          file, line_number,
          "expected 4 numbers (x,y,w,h) or 8 (corners), got " + std::to_string(n.size()));
  }
}

std::string format_number(double value) {
  std::array<char, 32> text{};
  const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
  return std::string(text.data(), result.ptr);
}

std::string format_row(const ResultRow& row) {
  switch (row.kind) {
    case ResultRow::Kind::initialised:
      return "1";
    case ResultRow::Kind::failure:
      return "2";
    case ResultRow::Kind::skipped:
      return "0";
    case ResultRow::Kind::box:
      break;
  }
  const Box& b = row.box;
  return format_number(b.x) + "," + format_number(b.y) + "," + format_number(b.w) + "," +
         format_number(b.h);
}

}  // namespace

std::vector<ResultRow> read_result_rows(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw base::InputError(file, 0, "cannot open file");
  std::vector<ResultRow> rows;
  std::string line;
  int line_number = 0;
  int first_blank = 0;
  while (std::getline(in, line)) {
    ++line_number;
    if (is_blank(line)) {
      if (first_blank == 0) first_blank = line_number;
      continue;
    }
    if (first_blank != 0) {
      throw base::InputError(file, first_blank, "blank row before the end of the file");
    }
    rows.push_back(row_from_numbers(file, line_number, parse_numbers(file, line_number, line)));
  }
  return rows;
}

std::vector<Box> read_boxes(const std::filesystem::path& file) {
  const std::vector<ResultRow> rows = read_result_rows(file);
  std::vector<Box> boxes;
  boxes.reserve(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].kind != ResultRow::Kind::box) {
      throw base::InputError(file, static_cast<int>(i + 1), "expected a box, got a VOT code");
    }
    boxes.push_back(rows[i].box);
  }
  return boxes;
}

std::vector<Box> read_corner_boxes(const std::filesystem::path& file) {
  std::vector<Box> boxes = read_boxes(file);
  for (Box& b : boxes) b = Box{b.x, b.y, b.w - b.x, b.h - b.y};
  return boxes;
}

bool is_trajectory(const std::vector<ResultRow>& rows) {
  return std::any_of(rows.begin(), rows.end(),
                     [](const ResultRow& r) { return r.kind != ResultRow::Kind::box; });
}

void write_result_rows(const std::filesystem::path& file, const std::vector<ResultRow>& rows) {
  std::ostringstream text;
  for (const ResultRow& row : rows) text << format_row(row) << '\n';
  base::write_file_atomically(file, text.str());
}

void write_boxes(const std::filesystem::path& file, const std::vector<Box>& boxes) {
  std::vector<ResultRow> rows;
  rows.reserve(boxes.size());
  for (const Box& b : boxes) rows.push_back({ResultRow::Kind::box, b});
  write_result_rows(file, rows);
}

}  // namespace rgbt::eval
