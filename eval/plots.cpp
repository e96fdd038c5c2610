// Draws the benchmarks' precision and success curves as PNG line plots with OpenCV.
#include "eval/plots.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <stdexcept>

namespace rgbt::eval {
namespace {

constexpr int canvas_width = 900;
constexpr int canvas_height = 700;
constexpr int font = cv::FONT_HERSHEY_SIMPLEX;
constexpr int curve_thickness = 2;

// Lines are drawn with fixed-point coordinates so that anti-aliasing places them sub-pixel.
constexpr int shift = 4;
constexpr double subpixel = 1 << shift;

const cv::Scalar black(0, 0, 0);
const cv::Scalar grey(110, 110, 110);
const cv::Scalar grid(228, 228, 228);
const cv::Scalar white(255, 255, 255);

// Tableau's ten colours (BGR): matplotlib's default cycle, so the plots read like the usual ones.
const cv::Scalar palette[] = {
    {180, 119, 31}, {14, 127, 255},  {44, 160, 44},   {40, 39, 214},  {189, 103, 148},
    {75, 86, 140},  {194, 119, 227}, {127, 127, 127}, {34, 189, 188}, {207, 190, 23},
};
constexpr std::size_t palette_size = std::size(palette);

// Dash lengths in pixels; no gap draws a solid line.
struct LineStyle {
  double on = 0.0;
  double off = 0.0;
};
const LineStyle styles[] = {{0.0, 0.0}, {12.0, 7.0}, {2.0, 5.0}};

struct Pen {
  cv::Scalar colour;
  LineStyle style;
};

// Past the palette the colours repeat, so the line style tells those curves apart.
Pen pen_for(std::size_t index) {
  return {palette[index % palette_size], styles[(index / palette_size) % std::size(styles)]};
}

// Maps data coordinates (x from the thresholds, y in [0, 1]) into the plot area.
struct Axes {
  cv::Rect area;
  double x_min = 0.0;
  double x_max = 1.0;

  cv::Point2d to_pixel(double x, double y) const {
    return {area.x + (x - x_min) / (x_max - x_min) * area.width, area.y + (1.0 - y) * area.height};
  }
};

cv::Point fixed(const cv::Point2d& p) { return {cvRound(p.x * subpixel), cvRound(p.y * subpixel)}; }

void draw_segment(cv::Mat& canvas, const cv::Point2d& a, const cv::Point2d& b, const Pen& pen) {
  cv::line(canvas, fixed(a), fixed(b), pen.colour, curve_thickness, cv::LINE_AA, shift);
}

// The dash phase carries over from segment to segment so that dashes keep their length on
// curves sampled every few pixels.
void draw_dashed(cv::Mat& canvas, const std::vector<cv::Point2d>& path, const Pen& pen) {
  const double period = pen.style.on + pen.style.off;
  double phase = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const cv::Point2d step = path[i] - path[i - 1];
    const double length = std::hypot(step.x, step.y);
    for (double done = 0.0; done < length;) {
      const bool inked = phase < pen.style.on;
      const double run = std::min(length - done, (inked ? pen.style.on : period) - phase);
      if (inked) {
        draw_segment(canvas, path[i - 1] + step * (done / length),
                     path[i - 1] + step * ((done + run) / length), pen);
      }
      done += run;
      phase = std::fmod(phase + run, period);
    }
  }
}

void draw_path(cv::Mat& canvas, const std::vector<cv::Point2d>& path, const Pen& pen) {
  if (pen.style.off > 0.0) return draw_dashed(canvas, path, pen);
  std::vector<cv::Point> points;
  for (const cv::Point2d& p : path) points.push_back(fixed(p));
  cv::polylines(canvas, points, false, pen.colour, curve_thickness, cv::LINE_AA, shift);
}

// A NaN sample (a threshold no frame could be measured at) leaves a gap instead of a jump to 0.
void draw_curve(cv::Mat& canvas, const Axes& axes, const std::vector<double>& x,
                const std::vector<double>& values, const Pen& pen) {
  std::vector<cv::Point2d> path;
  for (std::size_t i = 0; i <= values.size(); ++i) {
    if (i < values.size() && std::isfinite(values[i])) {
      path.push_back(axes.to_pixel(x[i], std::clamp(values[i], 0.0, 1.0)));
      continue;
    }
    if (path.size() > 1) draw_path(canvas, path, pen);
    path.clear();
  }
}

enum class Align { left, centre, right };

// Places text by its vertical middle, which keeps labels centred on their ticks.
void put_text(cv::Mat& canvas, const std::string& text, cv::Point at, Align align, double scale,
              int thickness = 1) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, font, scale, thickness, &baseline);
  const int shift_x =
      align == Align::left ? 0 : (align == Align::centre ? size.width / 2 : size.width);
  cv::putText(canvas, text, {at.x - shift_x, at.y + size.height / 2}, font, scale, black, thickness,
              cv::LINE_AA);
}

// Hershey fonts cannot be rotated, so the label is drawn on its own strip and the strip turned.
void put_vertical_text(cv::Mat& canvas, const std::string& text, cv::Point centre, double scale) {
  int baseline = 0;
  const cv::Size size = cv::getTextSize(text, font, scale, 1, &baseline);
  cv::Mat strip(size.height + 2 * baseline, size.width + 4, canvas.type(), white);
  cv::putText(strip, text, {2, size.height + baseline}, font, scale, black, 1, cv::LINE_AA);
  cv::rotate(strip, strip, cv::ROTATE_90_COUNTERCLOCKWISE);
  const cv::Rect place(centre.x - strip.cols / 2, centre.y - strip.rows / 2, strip.cols,
                       strip.rows);
  strip.copyTo(canvas(place & cv::Rect(0, 0, canvas.cols, canvas.rows)));
}

std::string fixed_text(double value, int decimals) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, value);
  return text;
}

// A 1, 2 or 5 times a power of ten, giving about ten ticks over the range.
double tick_step(double range) {
  const double magnitude = std::pow(10.0, std::floor(std::log10(range / 10.0)));
  for (const double factor : {1.0, 2.0, 5.0}) {
    if (factor * magnitude >= range / 10.0 - 1e-12) return factor * magnitude;
  }
  return 10.0 * magnitude;
}

int tick_decimals(double step) {
  return step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
}

// Ticks at whole multiples of the step, so that 0.1 steps do not drift to 0.30000000000000004
// and the first tick reads 0 rather than -0.
std::vector<double> ticks(double low, double high, double step) {
  std::vector<double> values;
  for (auto k = static_cast<long>(std::ceil(low / step - 1e-9));
       static_cast<double>(k) * step <= high + 1e-9 * step; ++k) {
    values.push_back(static_cast<double>(k) * step);
  }
  return values;
}

constexpr int tick_length = 6;
constexpr double tick_scale = 0.5;
constexpr double label_scale = 0.62;

void draw_x_axis(cv::Mat& canvas, const Axes& axes, const std::string& label) {
  const double step = tick_step(axes.x_max - axes.x_min);
  const int bottom = axes.area.br().y;
  for (const double x : ticks(axes.x_min, axes.x_max, step)) {
    const int px = cvRound(axes.to_pixel(x, 0.0).x);
    cv::line(canvas, {px, axes.area.y}, {px, bottom}, grid, 1);
    cv::line(canvas, {px, bottom}, {px, bottom - tick_length}, black, 1);
    put_text(canvas, fixed_text(x, tick_decimals(step)), {px, bottom + 16}, Align::centre,
             tick_scale);
  }
  put_text(canvas, label, {axes.area.x + axes.area.width / 2, bottom + 48}, Align::centre,
           label_scale);
}

void draw_y_axis(cv::Mat& canvas, const Axes& axes, const std::string& label) {
  const double step = 0.1;
  const int left = axes.area.x;
  for (const double y : ticks(0.0, 1.0, step)) {
    const int py = cvRound(axes.to_pixel(axes.x_min, y).y);
    cv::line(canvas, {left, py}, {axes.area.br().x, py}, grid, 1);
    cv::line(canvas, {left, py}, {left + tick_length, py}, black, 1);
    put_text(canvas, fixed_text(y, tick_decimals(step)), {left - 8, py}, Align::right, tick_scale);
  }
  put_vertical_text(canvas, label, {left - 58, axes.area.y + axes.area.height / 2}, label_scale);
}

// Best first; a NaN score says nothing about rank, so it goes last.
std::vector<std::size_t> ranked(const std::vector<PlotCurve>& curves) {
  std::vector<std::size_t> order(curves.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    const double sa = curves[a].score;
    const double sb = curves[b].score;
    return std::isnan(sb) ? !std::isnan(sa) : sa > sb;
  });
  return order;
}

std::string legend_text(const PlotCurve& curve) {
  return curve.label + " [" + fixed_text(curve.score, 3) + "]";
}

// Precision curves rise towards the right and success curves fall, so the legend goes in the
// lower corner on the side where the curves are high, away from where they are low.
bool rises(const PlotCurve& curve) { return curve.values.front() < curve.values.back(); }

void draw_legend(cv::Mat& canvas, const Axes& axes, const std::vector<PlotCurve>& curves) {
  if (curves.empty()) return;
  constexpr int padding = 10;
  constexpr int sample_length = 40;
  constexpr int gap = 8;
  constexpr int margin = 12;
  constexpr double full_row = 24.0;
  // Many trackers shrink the rows rather than spill out of the plot area.
  const int room = axes.area.height - 2 * margin - 2 * padding;
  const double fit = std::min(1.0, room / (full_row * static_cast<double>(curves.size())));
  const double scale = 0.5 * fit;
  const int row = static_cast<int>(full_row * fit);

  int text_width = 0;
  for (const PlotCurve& curve : curves) {
    int baseline = 0;
    text_width =
        std::max(text_width, cv::getTextSize(legend_text(curve), font, scale, 1, &baseline).width);
  }
  const cv::Size box(2 * padding + sample_length + gap + text_width,
                     2 * padding + row * static_cast<int>(curves.size()));
  const int x =
      rises(curves.front()) ? axes.area.br().x - margin - box.width : axes.area.x + margin;
  const cv::Rect frame(x, axes.area.br().y - margin - box.height, box.width, box.height);
  cv::rectangle(canvas, frame, white, cv::FILLED);
  cv::rectangle(canvas, frame, grey, 1);

  int y = frame.y + padding + row / 2;
  for (const std::size_t i : ranked(curves)) {
    const double left = frame.x + padding;
    draw_path(canvas,
              {{left, static_cast<double>(y)}, {left + sample_length, static_cast<double>(y)}},
              pen_for(i));
    put_text(canvas, legend_text(curves[i]), {frame.x + padding + sample_length + gap, y},
             Align::left, scale);
    y += row;
  }
}

// Margins leave room for the title above, the tick labels and axis labels left and below.
cv::Rect plot_area() {
  constexpr int left = 100;
  constexpr int top = 60;
  constexpr int right = 40;
  constexpr int bottom = 90;
  return {left, top, canvas_width - left - right, canvas_height - top - bottom};
}

void check(const std::filesystem::path& png, const PlotSpec& spec) {
  const auto fail = [&](const std::string& why) {
    throw std::invalid_argument("plot " + png.string() + ": " + why);
  };
  if (spec.x.size() < 2 || !(spec.x.back() > spec.x.front())) fail("needs increasing thresholds");
  for (const PlotCurve& curve : spec.curves) {
    if (curve.values.size() != spec.x.size()) {
      fail(curve.label + " has the wrong number of samples");
    }
  }
}

void save(const std::filesystem::path& png, const cv::Mat& canvas) {
  if (png.has_parent_path()) std::filesystem::create_directories(png.parent_path());
  bool written = false;
  try {
    written = cv::imwrite(png.string(), canvas);
  } catch (const cv::Exception&) {
    // An unknown extension throws rather than returning false; both mean no file.
  }
  if (!written) throw std::runtime_error("cannot write plot " + png.string());
}

// What one plot shows, taken from a Score.
struct Metric {
  std::string file;  // the PNG's stem
  std::string title;
  std::string x_label;
  std::string y_label;
  const std::vector<double>* x;
  double Score::*score;
  std::vector<double> Curves::*values;
  bool per_attribute;
};

std::vector<Metric> metrics(Protocol protocol) {
  const bool rgbt234 = protocol == Protocol::rgbt234;
  std::vector<Metric> list = {
      {"precision", rgbt234 ? "Precision plot (MPR)" : "Precision plot",
       "Location error threshold (px)", "Precision", &precision_thresholds(), &Score::pr,
       &Curves::precision, true},
      {"success", rgbt234 ? "Success plot (MSR)" : "Success plot", "Overlap threshold",
       "Success rate", &success_thresholds(protocol), &Score::sr, &Curves::success, true},
  };
  if (protocol == Protocol::lasher) {
    list.push_back({"normalized_precision", "Normalized precision plot",
                    "Normalized location error threshold", "Normalized precision",
                    &normalized_precision_thresholds(), &Score::npr, &Curves::normalized_precision,
                    false});
  }
  return list;
}

PlotCurve curve_of(const std::string& name, const Score& score, const Metric& metric) {
  return {name, score.*metric.score, score.curves.*metric.values};
}

PlotSpec overall_spec(const Metric& metric, const std::vector<TrackerReport>& reports) {
  PlotSpec spec{metric.title, metric.x_label, metric.y_label, *metric.x, {}};
  for (const TrackerReport& r : reports) {
    if (r.overall) spec.curves.push_back(curve_of(r.name, *r.overall, metric));
  }
  return spec;
}

// Trackers missing some sequences can see fewer of an attribute's sequences; the title then
// shows the range rather than pretend they all saw the same.
std::string sequence_count(std::size_t fewest, std::size_t most) {
  const std::string count =
      fewest == most ? std::to_string(most) : std::to_string(fewest) + "-" + std::to_string(most);
  return count + (most == 1 ? " sequence" : " sequences");
}

PlotSpec attribute_spec(const Metric& metric, const std::string& attribute,
                        const std::vector<TrackerReport>& reports) {
  PlotSpec spec{"", metric.x_label, metric.y_label, *metric.x, {}};
  std::size_t fewest = std::numeric_limits<std::size_t>::max();
  std::size_t most = 0;
  for (const TrackerReport& r : reports) {
    const auto entry = r.attributes.find(attribute);
    if (!r.overall || entry == r.attributes.end()) continue;
    spec.curves.push_back(curve_of(r.name, entry->second.score, metric));
    fewest = std::min(fewest, entry->second.sequences);
    most = std::max(most, entry->second.sequences);
  }
  spec.title = metric.title + " - " + attribute + " (" + sequence_count(fewest, most) + ")";
  return spec;
}

std::set<std::string> attribute_names(const std::vector<TrackerReport>& reports) {
  std::set<std::string> names;
  for (const TrackerReport& r : reports) {
    if (!r.overall) continue;
    for (const auto& entry : r.attributes) names.insert(entry.first);
  }
  return names;
}

}  // namespace

void draw_plot(const std::filesystem::path& png, const PlotSpec& spec) {
  check(png, spec);
  cv::Mat canvas(canvas_height, canvas_width, CV_8UC3, white);
  const Axes axes{plot_area(), spec.x.front(), spec.x.back()};
  put_text(canvas, spec.title, {canvas_width / 2, 30}, Align::centre, 0.8, 2);
  draw_x_axis(canvas, axes, spec.x_label);
  draw_y_axis(canvas, axes, spec.y_label);
  cv::rectangle(canvas, axes.area, black, 1);
  // The worst curve goes down first so that the leaders stay visible where curves cross.
  const std::vector<std::size_t> order = ranked(spec.curves);
  for (auto i = order.rbegin(); i != order.rend(); ++i) {
    draw_curve(canvas, axes, spec.x, spec.curves[*i].values, pen_for(*i));
  }
  draw_legend(canvas, axes, spec.curves);
  save(png, canvas);
}

std::vector<std::filesystem::path> write_plots(const std::filesystem::path& directory,
                                               Protocol protocol,
                                               const std::vector<TrackerReport>& reports) {
  std::vector<std::filesystem::path> written;
  const auto write = [&](const std::string& file, const PlotSpec& spec) {
    if (spec.curves.empty()) return;
    const std::filesystem::path png = directory / (file + ".png");
    draw_plot(png, spec);
    written.push_back(png);
  };
  const std::vector<Metric> list = metrics(protocol);
  for (const Metric& metric : list) write(metric.file, overall_spec(metric, reports));
  for (const std::string& attribute : attribute_names(reports)) {
    for (const Metric& metric : list) {
      if (metric.per_attribute) {
        write(metric.file + "_" + attribute, attribute_spec(metric, attribute, reports));
      }
    }
  }
  return written;
}

}  // namespace rgbt::eval
