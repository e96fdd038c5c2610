// Precision and success plots as PNG, in the style of the RGBT234 paper's Fig. 6.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "eval/report.h"

namespace rgbt::eval {

struct PlotCurve {
  std::string label;  // tracker name; the legend shows "name [score]"
  double score = 0.0;
  std::vector<double> values;  // one per x sample, fractions in [0, 1]
};

struct PlotSpec {
  std::string title;
  std::string x_label;
  std::string y_label;
  std::vector<double> x;  // the thresholds the curves are sampled at
  std::vector<PlotCurve> curves;
};

// Draws one plot; the legend lists the curves ranked by score, best first.
void draw_plot(const std::filesystem::path& png, const PlotSpec& spec);

// precision.png and success.png over all sequences, then precision_<ATTR>.png and
// success_<ATTR>.png for each attribute; returns the files written.
std::vector<std::filesystem::path> write_plots(const std::filesystem::path& directory,
                                               Protocol protocol,
                                               const std::vector<TrackerReport>& reports);

}  // namespace rgbt::eval
