// Writing and reading calibration files; the reader refuses what the writer would never write.
#include "calibration/calibration_file.h"

#include <cstdio>
#include <ctime>
#include <sstream>
#include <stdexcept>

#include "base/atomic_file.h"
#include "base/json.h"
#include "base/utc_time.h"
#include "base/yaml_reader.h"

namespace rgbt::calibration {
namespace {

using base::Range;
using base::Reader;

std::int64_t unix_from_utc(const std::string& text) {
  std::tm utc{};
  std::istringstream in(text);
  in >> std::get_time(&utc, "%Y-%m-%dT%H:%M:%SZ");
  if (in.fail())
    throw std::invalid_argument("\"" + text + "\" is not a UTC time like 2026-12-14T21:30:00Z");
  return static_cast<std::int64_t>(timegm(&utc));
}

std::string pair_text(const Eigen::Vector2d& p) {
  char text[64];
  std::snprintf(text, sizeof text, "[%.4f, %.4f]", p.x(), p.y());
  return text;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6g", v);
  return text;
}

std::string quoted(const std::string& text) { return base::json_string(text); }

// A fit's residuals: a calibration whose points miss by more than this fits nothing.
const Range residual_px{0, 1000, "pixels"};

// A point as [x, y].
std::function<void(const YAML::Node&)> point_value(Reader& r, Eigen::Vector2d& out) {
  return [&r, &out](const YAML::Node& n) {
    std::vector<double> xy;
    r.value(xy)(n);
    if (xy.size() != 2) r.fail(n, r.where() + ": expected [x, y]");
    out = {xy[0], xy[1]};
  };
}

// [[a, b, tx], [c, d, ty]], and a homography's third row [g, h, 1].
void read_matrix(Reader& r, const YAML::Node& node, const std::vector<std::vector<double>>& rows,
                 calibration::AlignmentModel& model) {
  const bool homography = model.kind == calibration::AlignmentKind::homography;
  const std::size_t expected = homography ? 3 : 2;
  bool shaped = rows.size() == expected;
  for (const std::vector<double>& row : rows) shaped = shaped && row.size() == 3;
  if (!shaped)
    r.fail(node, homography ? "matrix: a homography expects [[a, b, tx], [c, d, ty], [g, h, 1]]"
                            : "matrix: expected [[a, b, tx], [c, d, ty]]");
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      model.matrix(i, j) = rows[static_cast<std::size_t>(i)][static_cast<std::size_t>(j)];
  if (!homography) return;
  if (rows[2][2] != 1.0) r.fail(node, "matrix: a homography's last entry must be 1");
  model.perspective << rows[2][0], rows[2][1];
}

// A frame size as [width, height].
void read_size(Reader& r, const YAML::Node& node, const std::string& key,
               const std::vector<int>& size, int& width, int& height) {
  if (size.size() != 2) r.fail(node, key + ": expected [width, height]");
  for (const int side : size)
    if (!base::frame_side_px.holds(side))
      r.fail(node, key + ": " + base::frame_side_px.refusal(std::to_string(side)));
  width = size[0];
  height = size[1];
}

void read_calibration(Reader& r, const YAML::Node& root, calibration::Calibration& c) {
  std::string created;
  std::vector<std::vector<double>> matrix;
  std::vector<int> size;
  const auto points = [&r, &c](const YAML::Node& n) {
    if (!n.IsSequence()) r.fail(n, "points: expected a list");
    for (const YAML::Node& item : n) {
      calibration::CalibrationPoint p;
      r.section(item, "points[]",
                {{"infrared", point_value(r, p.pair.infrared)},
                 {"visible", point_value(r, p.pair.visible)},
                 {"residual_px", r.value(p.residual_px, residual_px)},
                 {"frames", r.value(p.frames, {1, 1000, "frames averaged"})},
                 {"spread_px", r.value(p.spread_px, residual_px)},
                 {"table_deg", r.value(p.table_deg, {-360, 360, "within a turn either way"})}});
      if (c.points.size() == base::max_yaml_list_length)
        r.fail(item, "points: more than " + std::to_string(base::max_yaml_list_length));
      c.points.push_back(p);
    }
  };
  const auto model = [&r, &c](const YAML::Node& n) {
    try {
      c.model.kind = calibration::alignment_kind_named(n.as<std::string>());
    } catch (const std::invalid_argument& e) {
      r.fail(n, std::string("model: ") + e.what());
    }
  };
  double dx = 0.0;
  double dy = 0.0;
  double scale = 0.0;
  std::vector<int> thermal_size;
  r.section(root, "",
            {{"model", model},
             {"matrix", r.value(matrix)},
             {"dx", r.value(dx)},
             {"dy", r.value(dy)},
             {"scale", r.value(scale)},
             {"rms_px", r.value(c.rms_px, residual_px)},
             {"points", points},
             {"created", r.value(created)},
             {"visible_camera", r.value(c.visible_camera)},
             {"infrared_camera", r.value(c.infrared_camera)},
             {"software_version", r.value(c.software_version)},
             {"size", r.value(size)},
             {"thermal_size", r.value(thermal_size)}});
  for (const char* key :
       {"model", "matrix", "created", "visible_camera", "infrared_camera", "size"})
    if (!root[key]) r.fail(root, std::string("missing key \"") + key + "\"");
  read_matrix(r, root["matrix"], matrix, c.model);
  if (c.model.kind == calibration::AlignmentKind::translation &&
      !c.model.matrix.leftCols<2>().isIdentity(1e-12))
    r.fail(root["matrix"], "matrix: a translation's left 2×2 must be the identity");
  if (std::abs(dx - c.model.dx()) > 1e-3 || std::abs(dy - c.model.dy()) > 1e-3)
    r.fail(root["dx"], "dx, dy: disagree with the matrix's last column");
  read_size(r, root["size"], "size", size, c.width, c.height);
  // Files from before thermal cameras had their own size were made with the CCD's.
  c.thermal_width = c.width;
  c.thermal_height = c.height;
  if (root["thermal_size"])
    read_size(r, root["thermal_size"], "thermal_size", thermal_size, c.thermal_width,
              c.thermal_height);
  if (root["scale"] && std::abs(scale - c.model.scale()) > 1e-4 * c.model.scale())
    r.fail(root["scale"], "scale: disagrees with the matrix (" + number(c.model.scale()) + ")");
  const std::string implausible = calibration::implausibility(c.model, c.width, c.height);
  if (!implausible.empty()) r.fail(root["matrix"], "matrix: " + implausible);
  try {
    c.created_s = unix_from_utc(created);
  } catch (const std::invalid_argument& e) {
    r.fail(root["created"], std::string("created: ") + e.what());
  }
}

}  // namespace

std::string matrix_text(const calibration::AlignmentModel& model) {
  const Eigen::Matrix3d m = model.homography();
  const int rows = model.kind == calibration::AlignmentKind::homography ? 3 : 2;
  std::string text = "[";
  for (int i = 0; i < rows; ++i)
    text += std::string(i ? ", [" : "[") + number(m(i, 0)) + ", " + number(m(i, 1)) + ", " +
            number(m(i, 2)) + "]";
  return text + "]";
}

void save_calibration(const std::filesystem::path& file, const calibration::Calibration& c) {
  std::ostringstream y;
  y << "# rgbt-rig alignment calibration: maps thermal (infrared) pixels onto CCD (visible) "
       "pixels,\n# visible = matrix · [x_ir, y_ir, 1]. Made by `rgbt-rig calibrate`.\n";
  y << "model: " << calibration::to_string(c.model.kind) << "\n";
  y << "matrix: " << matrix_text(c.model) << "\n";
  y << "dx: " << number(c.model.dx()) << "\ndy: " << number(c.model.dy()) << "\n";
  y << "scale: " << number(c.model.scale()) << "  # CCD pixels per thermal pixel\n";
  y << "rms_px: " << number(c.rms_px) << "\n";
  y << "size: [" << c.width << ", " << c.height << "]  # the CCD's\n";
  y << "thermal_size: [" << c.thermal_width << ", " << c.thermal_height << "]\n";
  y << "created: " << base::utc_text(c.created_s) << "\n";
  y << "visible_camera: " << quoted(c.visible_camera) << "\n";
  y << "infrared_camera: " << quoted(c.infrared_camera) << "\n";
  y << "software_version: " << quoted(c.software_version) << "\n";
  y << (c.points.empty() ? "points: []\n" : "points:\n");  // an empty list must still be one
  for (const calibration::CalibrationPoint& p : c.points)
    y << "  - {infrared: " << pair_text(p.pair.infrared)
      << ", visible: " << pair_text(p.pair.visible) << ", residual_px: " << number(p.residual_px)
      << ", frames: " << p.frames << ", spread_px: " << number(p.spread_px)
      << ", table_deg: " << number(p.table_deg) << "}\n";
  base::write_file_atomically(file, y.str());
}

calibration::Calibration load_calibration(const std::filesystem::path& file) {
  const YAML::Node root = base::load_yaml_file(file, "the calibration");
  Reader reader(file.string());
  if (!root.IsMap()) reader.fail(root, "expected a calibration (a map of keys)");
  calibration::Calibration c;
  read_calibration(reader, root, c);
  return c;
}

std::string calibration_json(const calibration::Calibration& c) {
  const Eigen::Matrix3d m = c.model.homography();
  const int rows = c.model.kind == calibration::AlignmentKind::homography ? 3 : 2;
  std::ostringstream j;
  j << "{\"model\":" << quoted(std::string(calibration::to_string(c.model.kind)))
    << ",\"dx\":" << base::json_number(c.model.dx())
    << ",\"dy\":" << base::json_number(c.model.dy()) << ",\"matrix\":[";
  for (int i = 0; i < rows; ++i)
    j << (i ? ",[" : "[") << base::json_number(m(i, 0)) << "," << base::json_number(m(i, 1)) << ","
      << base::json_number(m(i, 2)) << "]";
  j << "],\"scale\":" << base::json_number(c.model.scale()) << ",\"size\":[" << c.width << ","
    << c.height << "],\"thermal_size\":[" << c.thermal_width << "," << c.thermal_height
    << "],\"rms_px\":" << base::json_number(c.rms_px) << ",\"points\":[";
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const calibration::CalibrationPoint& p = c.points[i];
    j << (i ? "," : "") << "{\"infrared\":[" << base::json_number(p.pair.infrared.x()) << ","
      << base::json_number(p.pair.infrared.y()) << "],\"visible\":["
      << base::json_number(p.pair.visible.x()) << "," << base::json_number(p.pair.visible.y())
      << "],\"residual_px\":" << base::json_number(p.residual_px) << ",\"frames\":" << p.frames
      << ",\"spread_px\":" << base::json_number(p.spread_px) << "}";
  }
  j << "]}\n";
  return j.str();
}

}  // namespace rgbt::calibration
