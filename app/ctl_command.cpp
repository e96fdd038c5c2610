// `rgbt-rig ctl URL COMMAND …`: the console's JSON API from a shell, the same calls the page makes.
#include <httplib.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "app/commands.h"
#include "base/json.h"

namespace rgbt::app {
namespace {

struct CtlOptions {
  std::string url;
  std::vector<std::string> words;  // COMMAND and its arguments
  std::string token;
  std::string token_file;
  std::optional<double> seconds;  // jog: how long to hold it
  std::optional<double> degrees;  // jog: how far to turn
};

// One API call: the path and, for a state-changing one, its JSON body.
struct ApiCall {
  std::string path;
  bool changes_state = true;
  nlohmann::json body = nlohmann::json::object();
};

const char* const usage =
    "status | target visible|infrared X Y W H | track-stop | "
    "jog left|right --seconds S|--degrees D | stop | home | estop | estop-clear | "
    "record-start NAME | record-stop";

// A number as typed: "120" stays an integer in the call, as a box file's would.
nlohmann::json number_in(const std::string& word, const char* what) {
  const nlohmann::json number = nlohmann::json::parse(word, nullptr, false);
  if (!number.is_number())
    throw std::invalid_argument(std::string("ctl target: ") + what + " \"" + word +
                                "\" is not a number");
  return number;
}

ApiCall call_for(const std::vector<std::string>& w) {
  const std::string& command = w.front();
  const auto arguments = [&](std::size_t n) {
    if (w.size() != n + 1)
      throw std::invalid_argument("ctl " + command + ": takes " + std::to_string(n) +
                                  " argument(s); " + usage);
  };
  if (command == "status") return arguments(0), ApiCall{"/api/status", false};
  if (command == "target") {
    arguments(5);
    const nlohmann::json box = {number_in(w[2], "x"), number_in(w[3], "y"), number_in(w[4], "w"),
                                number_in(w[5], "h")};
    return {"/api/target", true, {{"band", w[1]}, {"box", box}}};
  }
  if (command == "jog") return arguments(1), ApiCall{"/api/table/jog", true, {{"direction", w[1]}}};
  if (command == "record-start")
    return arguments(1), ApiCall{"/api/record/start", true, {{"name", w[1]}}};
  for (const auto& [word, path] : {std::pair{"track-stop", "/api/track/stop"},
                                   {"stop", "/api/table/stop"},
                                   {"home", "/api/table/home"},
                                   {"estop", "/api/estop"},
                                   {"estop-clear", "/api/estop/clear"},
                                   {"record-stop", "/api/record/stop"}})
    if (command == word) return arguments(0), ApiCall{path};
  throw std::invalid_argument("ctl: \"" + command + "\" is not a console command; " + usage);
}

std::string token_of(const CtlOptions& o) {
  if (o.token_file.empty()) return o.token;
  std::ifstream in(o.token_file);
  std::string token;
  if (!std::getline(in, token))
    throw std::runtime_error(o.token_file + ": cannot read the console token");
  return token;
}

// The call's answer as JSON; a refusal or no answer throws, naming the console's reason.
nlohmann::json answer_of(const httplib::Result& result, const std::string& url) {
  if (!result) throw std::runtime_error("ctl: " + url + ": " + httplib::to_string(result.error()));
  const nlohmann::json body = nlohmann::json::parse(result->body, nullptr, false);
  if (result->status / 100 != 2) {
    const std::string why = body.is_object() && body.contains("error")
                                ? body["error"].get<std::string>()
                                : result->body;
    throw std::runtime_error("ctl: " + std::to_string(result->status) + ": " + why);
  }
  return body;
}

httplib::Result send(httplib::Client& client, const ApiCall& call) {
  return call.changes_state ? client.Post(call.path, call.body.dump(), "application/json")
                            : client.Get(call.path);
}

nlohmann::json make(httplib::Client& client, const ApiCall& call, const std::string& url) {
  return answer_of(send(client, call), url);
}

double to_thousandths(double x) { return std::round(x * 1000.0) / 1000.0; }

// The jog's length: exactly one of --seconds and --degrees, within its range; only jog has one.
void check_jog_length(const CtlOptions& o) {
  const bool jog = o.words.front() == "jog";
  const bool timed = o.seconds.has_value();
  const bool turned = o.degrees.has_value();
  if (!jog && (timed || turned))
    throw std::invalid_argument("ctl " + o.words.front() +
                                ": only jog takes --seconds or --degrees");
  if (!jog) return;
  if (timed == turned)
    throw std::invalid_argument(
        "ctl jog: needs --seconds S or --degrees D, one of them: the table stops "
        "300 ms after the last jog it is sent");
  if (timed && !(*o.seconds > 0 && *o.seconds <= 600))
    throw std::invalid_argument("ctl jog: --seconds " + base::json_number(*o.seconds) +
                                " is outside (0, 600]");
  if (turned && !(*o.degrees > 0 && *o.degrees <= 360))
    throw std::invalid_argument("ctl jog: --degrees " + base::json_number(*o.degrees) +
                                " is outside (0, 360]");
}

double table_angle(httplib::Client& client, const std::string& url) {
  return make(client, {"/api/status", false}, url)["table"]["angle_deg"].get<double>();
}

// The page's hold, from a shell: the jog sent again every 100 ms (well inside the loop's 300 ms)
// until the seconds pass or the table has turned the degrees, then the table stopped. A refusal
// on the way (a soft limit) stops it too, and is said.
nlohmann::json keep_jogging(httplib::Client& client, const ApiCall& jog, const CtlOptions& o) {
  const auto started = std::chrono::steady_clock::now();
  const double from_deg = table_angle(client, o.url);
  const auto elapsed_s = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  };
  double turned_deg = 0;
  try {
    while (o.seconds ? elapsed_s() < *o.seconds : turned_deg < *o.degrees) {
      make(client, jog, o.url);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      if (o.degrees) turned_deg = std::abs(table_angle(client, o.url) - from_deg);
    }
  } catch (const std::runtime_error&) {
    make(client, {"/api/table/stop"}, o.url);
    throw;
  }
  const nlohmann::json stopped = make(client, {"/api/table/stop"}, o.url);
  return {{"jog", jog.body["direction"]},
          {"seconds", to_thousandths(elapsed_s())},
          {"turned_deg", to_thousandths(std::abs(table_angle(client, o.url) - from_deg))},
          {"then", stopped}};
}

void ctl(const CtlOptions& o) {
  const ApiCall call = call_for(o.words);
  check_jog_length(o);
  std::string base = o.url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  httplib::Client client(base);
  client.set_connection_timeout(5, 0);
  client.set_read_timeout(5, 0);
  const std::string token = token_of(o);
  if (!token.empty()) client.set_bearer_token_auth(token);
  if (o.words.front() == "jog") {
    std::cout << keep_jogging(client, call, o).dump() << "\n";
    return;
  }
  const httplib::Result result = send(client, call);
  answer_of(result, o.url);
  std::cout << result->body << "\n";
}

}  // namespace

void add_ctl_command(CLI::App& app) {
  auto options = std::make_shared<CtlOptions>();
  CLI::App* command = app.add_subcommand(
      "ctl", "Call a running rig's console (docs/console.md): status, target, jog, e-stop, …");
  command->add_option("url", options->url, "The console, e.g. http://127.0.0.1:8080")->required();
  command->add_option("command", options->words, usage)->required();
  command->add_option("--token", options->token, "The console's token");
  command->add_option("--token-file", options->token_file, "A file holding the console's token");
  command->add_option("--seconds", options->seconds, "jog: hold it this long, in (0, 600]");
  command->add_option("--degrees", options->degrees,
                      "jog: until the table has turned this far, in (0, 360]");
  command->callback([options] { ctl(*options); });
}

}  // namespace rgbt::app
