// Recording output edges, replaying scripted inputs, and the trace file format.
#include "drivers/gpio/fake_gpio.h"

#include <algorithm>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace rgbt::drivers {

std::vector<GpioEdge> read_gpio_edges(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + ": cannot open the GPIO script");
  std::vector<GpioEdge> edges;
  std::string text;
  for (int number = 1; std::getline(in, text); ++number) {
    if (text.empty() || text[0] == '#') continue;
    const std::string where = file.string() + ":" + std::to_string(number) + ": ";
    std::istringstream row(text);
    GpioEdge edge;
    std::string name;
    int level = -1;
    std::string rest;
    if (!(row >> edge.t_ns >> name >> level) || (row >> rest) || (level != 0 && level != 1))
      throw std::runtime_error(where + "expected \"<t_ns> <LINE> <0|1>\", got \"" + text + "\"");
    const std::optional<GpioLine> line = gpio_line_named(name);
    if (!line)
      throw std::runtime_error(where + "unknown line \"" + name +
                               "\" (STEP, DIR, ENABLE, LIMIT_CCW, LIMIT_CW, HOME, ESTOP)");
    if (!edges.empty() && edge.t_ns < edges.back().t_ns)
      throw std::runtime_error(where + "time runs backwards");
    edge.line = *line;
    edge.asserted = level == 1;
    edges.push_back(edge);
  }
  return edges;
}

void write_gpio_edges(const std::filesystem::path& file, const std::vector<GpioEdge>& edges) {
  std::ofstream out(file);
  out << "# rgbt-rig GPIO trace: <t_ns CLOCK_MONOTONIC> <LINE> <0|1 logical level>\n";
  for (const GpioEdge& e : edges)
    out << e.t_ns << " " << to_string(e.line) << " " << (e.asserted ? 1 : 0) << "\n";
  if (!out.flush()) throw std::runtime_error(file.string() + ": cannot write the GPIO trace");
}

FakeGpioLines::FakeGpioLines(rt::Clock& clock, std::size_t trace_capacity) : clock_(clock) {
  edges_.reserve(trace_capacity);
}

void FakeGpioLines::set(GpioLine output, bool asserted) {
  bool& level = levels_[static_cast<std::size_t>(output)];
  if (!is_output(output) || level == asserted) return;
  level = asserted;
  const GpioEdge edge{clock_.now_ns(), output, asserted};
  if (edges_.size() < edges_.capacity()) {
    edges_.push_back(edge);
  } else {
    ++edges_not_kept_;
  }
  if (listener_ != nullptr) listener_->on_edge(edge);
}

bool FakeGpioLines::get(GpioLine input) {
  const std::int64_t now = clock_.now_ns();
  for (; script_next_ < script_.size() && script_[script_next_].t_ns <= now; ++script_next_)
    levels_[static_cast<std::size_t>(script_[script_next_].line)] = script_[script_next_].asserted;
  return levels_[static_cast<std::size_t>(input)];
}

void FakeGpioLines::make_safe() {
  set(GpioLine::enable, false);
  set(GpioLine::step, false);
}

void FakeGpioLines::script_inputs(std::vector<GpioEdge> script) {
  for (const GpioEdge& e : script) {
    if (is_output(e.line))
      throw std::invalid_argument("a GPIO input script drives " + std::string(to_string(e.line)) +
                                  ", an output");
  }
  script_ = std::move(script);
  script_next_ = 0;
}

void FakeGpioLines::drive_input(GpioLine input, bool asserted) {
  levels_[static_cast<std::size_t>(input)] = asserted;
}

}  // namespace rgbt::drivers
