// Status line, summary and --stats JSON from the loop's records.
#include "rig/loop_report.h"

#include <cmath>
#include <cstdio>

#include "base/atomic_file.h"
#include "base/json.h"
#include "tracker/track_state.h"

namespace rgbt::rig {
namespace {

using rt::LoopCount;
using rt::LoopFigure;

// A figure's p-quantile in microseconds.
double us(const rt::LoopRegistry& registry, LoopFigure figure, double p) {
  return registry.figure(figure).percentile_us(p);
}
double max_us(const rt::LoopRegistry& registry, LoopFigure figure) {
  return static_cast<double>(registry.figure(figure).max_ns()) / 1000.0;
}

std::string format(const char* pattern, auto... values) {
  char text[512];
  std::snprintf(text, sizeof text, pattern, values...);
  return text;
}

// The watched alignment for the status line, loud when past tolerance.
std::string drift_text(const calibration::DriftState& d) {
  if (!d.known) return "";
  return format("  align %+.2f,%+.2f px%s", d.dx, d.dy, d.exceeded ? " DRIFTED: recalibrate" : "");
}

}  // namespace

void LoopReport::add(const CycleRecord& r) {
  if (cycles_ == 0) first_ns_ = line_ns_ = r.deadline_ns;
  ++cycles_;
  last_ns_ = r.deadline_ns;
  latest_ = r;
}

std::string LoopReport::status_line(const RigLoop& loop) {
  if (last_ns_ - line_ns_ < 1'000'000'000) return "";
  const double seconds = static_cast<double>(last_ns_ - line_ns_) / 1e9;
  const double fps = static_cast<double>(cycles_ - cycles_at_line_) / seconds;
  line_ns_ = last_ns_;
  cycles_at_line_ = cycles_;
  const rt::LoopRegistry& r = loop.figures();
  // The age's sign says which band was exposed first; the line says how far apart, as the
  // summary does.
  const double age_ms = std::abs(static_cast<double>(latest_.thermal_age_ns)) / 1e6;
  return format(
      "%6.1f s  %5.1f fps  late p99 %6.0f us  compute p99 %6.2f ms  misses %llu  drops %llu"
      "  unpaired %llu  ir reused %llu age %3.0f ms"
      "  %-9s conf %.2f  lost %llu back %llu  w %.2f/%.2f  bg %2d/%zu  table %7.2f deg%s%s%s",
      static_cast<double>(last_ns_ - first_ns_) / 1e9, fps, us(r, LoopFigure::lateness, 0.99),
      us(r, LoopFigure::compute, 0.99) / 1000.0,
      static_cast<unsigned long long>(r.count(LoopCount::misses)),
      static_cast<unsigned long long>(r.count(LoopCount::camera_drops)),
      static_cast<unsigned long long>(r.count(LoopCount::unpaired)),
      static_cast<unsigned long long>(r.count(LoopCount::thermal_reused)), age_ms,
      latest_.tracked ? track_state_name(latest_.state) : "-", latest_.confidence,
      static_cast<unsigned long long>(r.count(LoopCount::losses)),
      static_cast<unsigned long long>(r.count(LoopCount::reacquisitions)), latest_.visible_weight,
      latest_.infrared_weight, latest_.patch_weights.suppressed, PatchWeights{}.size(),
      latest_.table_deg, *latest_.safety ? "  HELD: " : "", latest_.safety,
      drift_text(latest_.drift).c_str());
}

LoopFigures figures_of(const rt::LoopRegistry& r) {
  LoopFigures f;
  f.cycles = r.count(LoopCount::cycles);
  f.misses = r.count(LoopCount::misses);
  f.lateness_us[0] = us(r, LoopFigure::lateness, 0.5);
  f.lateness_us[1] = us(r, LoopFigure::lateness, 0.99);
  f.lateness_us[2] = max_us(r, LoopFigure::lateness);
  f.compute_us[0] = us(r, LoopFigure::compute, 0.5);
  f.compute_us[1] = us(r, LoopFigure::compute, 0.99);
  f.compute_us[2] = max_us(r, LoopFigure::compute);
  f.tracker_us[0] = us(r, LoopFigure::tracker, 0.5);
  f.tracker_us[1] = us(r, LoopFigure::tracker, 0.99);
  f.drops = r.count(LoopCount::camera_drops) + r.count(LoopCount::records_dropped);
  f.unpaired = r.count(LoopCount::unpaired);
  f.tracked = r.count(LoopCount::tracked);
  f.thermal_reused = r.count(LoopCount::thermal_reused);
  f.thermal_age_ms[0] = us(r, LoopFigure::thermal_age, 0.5) / 1000.0;
  f.thermal_age_ms[1] = us(r, LoopFigure::thermal_age, 0.95) / 1000.0;
  f.thermal_age_ms[2] = max_us(r, LoopFigure::thermal_age) / 1000.0;
  // Micro-pixels: a pixel is a thousand of the histogram's microseconds.
  f.centre_error_px[0] = us(r, LoopFigure::centre_error, 0.5) / 1000.0;
  f.centre_error_px[1] = us(r, LoopFigure::centre_error, 0.95) / 1000.0;
  if (const std::uint64_t truth = r.count(LoopCount::truth_frames); truth > 0)
    f.tracking_success =
        static_cast<double>(r.count(LoopCount::successes)) / static_cast<double>(truth);
  f.losses = r.count(LoopCount::losses);
  f.reacquisitions = r.count(LoopCount::reacquisitions);
  f.drift_us[0] = us(r, LoopFigure::drift_stage, 0.5);
  f.drift_us[1] = max_us(r, LoopFigure::drift_stage);
  return f;
}

LoopFigures LoopReport::figures(const RigLoop& loop) const {
  LoopFigures f = figures_of(loop.figures());
  f.seconds = static_cast<double>(last_ns_ - first_ns_) / 1e9;
  f.drift = latest_.drift;
  return f;
}

std::string summary_text(const LoopFigures& f) {
  std::string text = format(
      "cycles %llu in %.1f s, tracked %llu frames, unpaired %llu, drops %llu, misses %llu\n"
      "loop lateness p50 %.0f us, p99 %.0f us, max %.0f us\n"
      "loop compute  p50 %.2f ms, p99 %.2f ms, max %.2f ms (the tracker: p50 %.2f ms, p99 %.2f "
      "ms)\n"
      "thermal frames reused %llu times, their age p50 %.0f ms, p95 %.0f ms, max %.0f ms\n"
      "centring error p50 %.1f px, p95 %.1f px\n"
      "target lost %llu times, re-acquired %llu times\n",
      static_cast<unsigned long long>(f.cycles), f.seconds,
      static_cast<unsigned long long>(f.tracked), static_cast<unsigned long long>(f.unpaired),
      static_cast<unsigned long long>(f.drops), static_cast<unsigned long long>(f.misses),
      f.lateness_us[0], f.lateness_us[1], f.lateness_us[2], f.compute_us[0] / 1000.0,
      f.compute_us[1] / 1000.0, f.compute_us[2] / 1000.0, f.tracker_us[0] / 1000.0,
      f.tracker_us[1] / 1000.0, static_cast<unsigned long long>(f.thermal_reused),
      f.thermal_age_ms[0], f.thermal_age_ms[1], f.thermal_age_ms[2], f.centre_error_px[0],
      f.centre_error_px[1], static_cast<unsigned long long>(f.losses),
      static_cast<unsigned long long>(f.reacquisitions));
  if (f.tracking_success >= 0.0)
    text += format(
        "tracking success %.1f%% of frames (tracked, overlap > 0.5 with the simulator's box)\n",
        100.0 * f.tracking_success);
  if (f.drift.estimates > 0)
    text += format(
        "alignment residual dx %+.2f px, dy %+.2f px (%llu estimates, %llu not confident, %llu "
        "deferred while the table turned; a cycle's share p50 %.2f ms, max %.2f ms)%s\n",
        f.drift.dx, f.drift.dy, static_cast<unsigned long long>(f.drift.estimates),
        static_cast<unsigned long long>(f.drift.refused),
        static_cast<unsigned long long>(f.drift.deferred), f.drift_us[0] / 1000.0,
        f.drift_us[1] / 1000.0,
        f.drift.exceeded ? ": past tolerance, the alignment has drifted; recalibrate" : "");
  return text;
}

void write_stats_json(const std::filesystem::path& file, const LoopFigures& f) {
  using base::json_number;
  const auto count = [](std::uint64_t n) { return json_number(static_cast<double>(n)); };
  const auto three = [](const double(&v)[3]) {
    return "{\"p50\":" + json_number(v[0]) + ",\"p99\":" + json_number(v[1]) +
           ",\"max\":" + json_number(v[2]) + "}";
  };
  std::string json =
      "{\"cycles\":" + count(f.cycles) + ",\"misses\":" + count(f.misses) +
      ",\"lateness_us\":" + three(f.lateness_us) + ",\"compute_us\":" + three(f.compute_us) +
      ",\"tracker_us\":{\"p50\":" + json_number(f.tracker_us[0]) +
      ",\"p99\":" + json_number(f.tracker_us[1]) + "},\"drops\":" + count(f.drops) +
      ",\"unpaired\":" + count(f.unpaired) + ",\"tracked\":" + count(f.tracked) +
      ",\"thermal_reused\":" + count(f.thermal_reused) +
      ",\"thermal_age_ms\":{\"p50\":" + json_number(f.thermal_age_ms[0]) +
      ",\"p95\":" + json_number(f.thermal_age_ms[1]) +
      ",\"max\":" + json_number(f.thermal_age_ms[2]) + "}" +
      ",\"centre_error_px\":{\"p50\":" + json_number(f.centre_error_px[0]) +
      ",\"p95\":" + json_number(f.centre_error_px[1]) + "}" + ",\"losses\":" + count(f.losses) +
      ",\"reacquisitions\":" + count(f.reacquisitions);
  if (f.tracking_success >= 0.0) json += ",\"tracking_success\":" + json_number(f.tracking_success);
  if (f.drift.estimates > 0)
    json += ",\"alignment_residual_px\":{\"dx\":" + json_number(f.drift.dx) +
            ",\"dy\":" + json_number(f.drift.dy) + ",\"estimates\":" + count(f.drift.estimates) +
            ",\"not_confident\":" + count(f.drift.refused) +
            ",\"deferred\":" + count(f.drift.deferred) +
            ",\"exceeded\":" + (f.drift.exceeded ? "true" : "false") + "}";
  base::write_file_atomically(file, json + "}\n");
}

}  // namespace rgbt::rig
