// `rgbt-rig ctl URL COMMAND …`: the console's JSON API from a shell, the same calls the page makes.
#include <httplib.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

#include "app/commands.h"

namespace rgbt::app {
namespace {

struct CtlOptions {
  std::string url;
  std::vector<std::string> words;  // COMMAND and its arguments
  std::string token;
  std::string token_file;
};

// One API call: the path and, for a state-changing one, its JSON body.
struct ApiCall {
  std::string path;
  bool changes_state = true;
  nlohmann::json body = nlohmann::json::object();
};

const char* const usage =
    "status | target visible|infrared X Y W H | track-stop | jog left|right | stop | home | "
    "estop | estop-clear | record-start NAME | record-stop";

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

void ctl(const CtlOptions& o) {
  const ApiCall call = call_for(o.words);
  std::string base = o.url;
  while (!base.empty() && base.back() == '/') base.pop_back();
  httplib::Client client(base);
  client.set_connection_timeout(5, 0);
  client.set_read_timeout(5, 0);
  const std::string token = token_of(o);
  if (!token.empty()) client.set_bearer_token_auth(token);
  const httplib::Result result = call.changes_state
                                     ? client.Post(call.path, call.body.dump(), "application/json")
                                     : client.Get(call.path);
  if (!result)
    throw std::runtime_error("ctl: " + o.url + ": " + httplib::to_string(result.error()));
  if (result->status / 100 != 2) {
    const nlohmann::json body = nlohmann::json::parse(result->body, nullptr, false);
    const std::string why = body.is_object() && body.contains("error")
                                ? body["error"].get<std::string>()
                                : result->body;
    throw std::runtime_error("ctl: " + std::to_string(result->status) + ": " + why);
  }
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
  command->callback([options] { ctl(*options); });
}

}  // namespace rgbt::app
