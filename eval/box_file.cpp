// Reads and writes the benchmarks' box files, with errors that name the file and the line.
#include "eval/box_file.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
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

// The row as written, with bytes that would not show (a byte-order mark, a control character)
// spelt as \xHH.
std::string visible_text(const std::string& line) {
  std::string text;
  for (const char c : line) {
    const auto byte = static_cast<unsigned char>(c);
    if (byte >= 0x20 && byte < 0x7f) {
      text += c;
    } else if (c != '\r') {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02X", byte);
      text += hex;
    }
  }
  return text;
}

// A number as the toolkits' MATLAB reads one: decimal digits with an optional sign, point and
// exponent, or NaN (a frame without a box). Hex, inf and what overflows a double are none.
const char* parse_number(const std::filesystem::path& file, int line_number,
                         const std::string& line, const char* cursor, double& value) {
  const char* end = cursor;
  if (*end == '+' || *end == '-') ++end;
  if (std::strncmp(end, "NaN", 3) == 0 || std::strncmp(end, "nan", 3) == 0) {
    value = std::numeric_limits<double>::quiet_NaN();
    return end + 3;
  }
  const char* digits = end;
  while (std::isdigit(static_cast<unsigned char>(*end)) || *end == '.') ++end;
  if (end == digits || (end == digits + 1 && *digits == '.')) return cursor;
  if (*end == 'e' || *end == 'E') {
    const char* exponent = end + 1;
    if (*exponent == '+' || *exponent == '-') ++exponent;
    if (!std::isdigit(static_cast<unsigned char>(*exponent))) return cursor;
    end = exponent;
    while (std::isdigit(static_cast<unsigned char>(*end))) ++end;
  }
  char* parsed = nullptr;
  value = std::strtod(cursor, &parsed);
  if (parsed != end) return cursor;
  if (!std::isfinite(value))
    throw base::InputError(file, line_number,
                           "row \"" + visible_text(line) + "\": " + std::string(cursor, end) +
                               " is not a finite number");
  return end;
}

std::vector<double> parse_numbers(const std::filesystem::path& file, int line_number,
                                  const std::string& line) {
  std::vector<double> numbers;
  const char* cursor = line.c_str();
  while (true) {
    while (*cursor == ' ' || *cursor == '\t' || *cursor == '\r') ++cursor;
    if (*cursor == '\0' || *cursor == '\n') break;
    double value = 0.0;
    const char* end = parse_number(file, line_number, line, cursor, value);
    const bool separated =
        *end == '\0' || *end == ',' || *end == ' ' || *end == '\t' || *end == '\r' || *end == '\n';
    if (end == cursor || !separated) {
      throw base::InputError(
          file, line_number,
          "unparseable row \"" + visible_text(line) + "\": expected decimal numbers");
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

std::string format_number(double value) {
  std::array<char, 32> text{};
  const auto result = std::to_chars(text.data(), text.data() + text.size(), value);
  return std::string(text.data(), result.ptr);
}

ResultRow row_from_numbers(const std::filesystem::path& file, int line_number,
                           const std::vector<double>& n, Sizes sizes) {
  switch (n.size()) {
    case 1:
      if (n[0] == 0.0) return {ResultRow::Kind::skipped, {}};
      if (n[0] == 1.0) return {ResultRow::Kind::initialised, {}};
      if (n[0] == 2.0) return {ResultRow::Kind::failure, {}};
      throw base::InputError(
          file, line_number,
          "a single number must be a VOT code 0, 1 or 2, got " + std::to_string(n[0]));
    case 4:
      if (sizes == Sizes::non_negative && (n[2] < 0.0 || n[3] < 0.0))
        throw base::InputError(
            file, line_number,
            "a negative width or height: " + format_number(n[2]) + " x " + format_number(n[3]));
      return {ResultRow::Kind::box, Box{n[0], n[1], n[2], n[3]}};
    case 8:
      return {ResultRow::Kind::box, box_from_corners(n)};
    default:
      throw base::InputError(
          file, line_number,
          "expected 4 numbers (x,y,w,h) or 8 (corners), got " + std::to_string(n.size()));
  }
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

// Each row of a text file, in order, to `take(line_number, line)`: a leading byte-order mark
// skipped, blank lines allowed only at the end, no line past `first_rows` rows (0: all of them).
template <typename Take>
void for_each_row(const std::filesystem::path& file, std::size_t first_rows, Take take) {
  std::ifstream in(file);
  if (!in) throw base::InputError(file, 0, "cannot open file");
  std::size_t rows = 0;
  std::string line;
  int line_number = 0;
  int first_blank = 0;
  while ((first_rows == 0 || rows < first_rows) && std::getline(in, line)) {
    if (++line_number == 1) drop_byte_order_mark(line);
    if (is_blank(line)) {
      if (first_blank == 0) first_blank = line_number;
      continue;
    }
    if (first_blank != 0) {
      throw base::InputError(file, first_blank, "blank row before the end of the file");
    }
    take(line_number, line);
    ++rows;
  }
}

}  // namespace

void drop_byte_order_mark(std::string& first_line) {
  if (first_line.starts_with("\xEF\xBB\xBF")) first_line.erase(0, 3);
}

std::vector<ResultRow> read_result_rows(const std::filesystem::path& file, Sizes sizes,
                                        std::size_t first_rows) {
  std::vector<ResultRow> rows;
  for_each_row(file, first_rows, [&](int line_number, const std::string& line) {
    rows.push_back(
        row_from_numbers(file, line_number, parse_numbers(file, line_number, line), sizes));
  });
  return rows;
}

std::vector<Box> read_boxes(const std::filesystem::path& file, Sizes sizes,
                            std::size_t first_rows) {
  const std::vector<ResultRow> rows = read_result_rows(file, sizes, first_rows);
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

std::vector<Box> read_truth_boxes(const std::filesystem::path& file, std::size_t first_rows) {
  std::vector<Box> boxes = read_boxes(file, Sizes::any, first_rows);
  for (Box& b : boxes) {
    if (!is_valid(b)) b = absent_target();
  }
  return boxes;
}

std::vector<double> read_confidences(const std::filesystem::path& file) {
  std::vector<double> values;
  for_each_row(file, 0, [&](int line_number, const std::string& line) {
    const std::vector<double> n = parse_numbers(file, line_number, line);
    if (n.size() != 1 || !(n[0] >= 0.0 && n[0] <= 1.0))
      throw base::InputError(
          file, line_number,
          "expected one confidence in [0, 1], got \"" + visible_text(line) + "\"");
    values.push_back(n[0]);
  });
  return values;
}

void write_confidences(const std::filesystem::path& file, const std::vector<double>& confidence) {
  std::ostringstream text;
  for (const double c : confidence) text << format_number(c) << '\n';
  base::write_file_atomically(file, text.str());
}

std::vector<Box> read_corner_boxes(const std::filesystem::path& file) {
  std::vector<Box> boxes = read_boxes(file);
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    Box& b = boxes[i];
    if (!is_finite(b) || (b.x == 0.0 && b.y == 0.0 && b.w == 0.0 && b.h == 0.0)) {
      b = absent_target();
      continue;
    }
    if (b.w < b.x || b.h < b.y)
      throw base::InputError(file, static_cast<int>(i + 1),
                             "corners x1 y1 x2 y2 with x2 below x1 or y2 below y1");
    b = Box{b.x, b.y, b.w - b.x, b.h - b.y};
  }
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
