// The file-backed GPIO lines: every output edge kept with its time on the rig's clock (and
// written as a trace file), inputs scripted from a file or driven by the simulated rig.
#pragma once

#include <filesystem>
#include <vector>

#include "drivers/gpio/gpio_lines.h"
#include "rt/clock.h"

namespace rgbt::drivers {

// One level change. In trace and script files: "<t_ns> <LINE> <0|1>" a line, levels logical;
// lines starting with '#' are comments (docs/gpio-trace.md).
struct GpioEdge {
  std::int64_t t_ns = 0;
  GpioLine line = GpioLine::step;
  bool asserted = false;
  bool operator==(const GpioEdge&) const = default;
};

// Reads a trace or an input script; throws std::runtime_error naming the file and line for a
// malformed row, an unknown line name, or time that runs backwards.
std::vector<GpioEdge> read_gpio_edges(const std::filesystem::path& file);
void write_gpio_edges(const std::filesystem::path& file, const std::vector<GpioEdge>& edges);

// Told of every output edge as it happens: the simulated turntable's motor driver.
class GpioEdgeListener {
 public:
  virtual ~GpioEdgeListener() = default;
  virtual void on_edge(const GpioEdge& edge) = 0;
};

class FakeGpioLines final : public GpioLines {
 public:
  // Keeps up to `trace_capacity` edges, allocated here; later edges are counted, not kept.
  explicit FakeGpioLines(rt::Clock& clock, std::size_t trace_capacity = 1 << 20);

  void set(GpioLine output, bool asserted) override;
  bool get(GpioLine input) override;
  void make_safe() override;

  // Input changes to apply as the clock passes their times.
  void script_inputs(std::vector<GpioEdge> script);
  // Drives an input now (the simulated rig's switches).
  void drive_input(GpioLine input, bool asserted);
  void listen(GpioEdgeListener* listener) { listener_ = listener; }

  const std::vector<GpioEdge>& edges() const { return edges_; }
  std::size_t edges_not_kept() const { return edges_not_kept_; }
  bool level(GpioLine line) const { return levels_[static_cast<std::size_t>(line)]; }

 private:
  rt::Clock& clock_;
  std::array<bool, gpio_line_count> levels_{};
  std::vector<GpioEdge> edges_;
  std::size_t edges_not_kept_ = 0;
  std::vector<GpioEdge> script_;
  std::size_t script_next_ = 0;
  GpioEdgeListener* listener_ = nullptr;
};

}  // namespace rgbt::drivers
