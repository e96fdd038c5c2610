// The HTTP layer the operator's console and the annotation workbench share: where it listens
// (through the front door, which keeps strangers from holding it and answers urgent calls
// itself), the token every change needs (compared in constant time, written 0600), bounded input,
// the compiled-in files and nothing else, and JSON answers and refusals naming the field.
#pragma once

#include <functional>
#include <initializer_list>
#include <memory>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <thread>

#include "operator/http/front_door.h"
#include "operator/http/listen_settings.h"
#include "operator/http/page_assets.h"
#include "tracker/box.h"

namespace httplib {
class Server;
struct Request;
struct Response;
}  // namespace httplib

namespace rgbt::op {

// A request refused: its HTTP status and the reason, naming the field where there is one.
struct Refusal {
  int status;
  std::string why;
};

// The token the settings give (console.token, or console.token_file when it exists), else a new
// one written 0600 to console.token_file or, without one, beside the rig's runtime files as
// rgbt-rig-ROLE-PORT.token; `where` says which, for the operator.
std::string console_token(const ListenSettings& settings, int port, std::string& where,
                          const std::string& role = "console");
// a and b equal, in a time that depends on their lengths only, not on where they differ.
bool same_token(const std::string& a, const std::string& b);

// What a call's JSON body holds, or a 400 naming the field.
// The text of field `key`, one of `choices` ("visible or infrared").
std::string choice_of(const nlohmann::json& body, const char* key,
                      std::initializer_list<const char*> choices);
// body.box as a box inside the width × height frame, 1-based like every box file of the rig.
Box box_of(const nlohmann::json& body, int width, int height);
// body[key] as a whole number of at least 1 (a frame, 1-based).
std::size_t frame_number_of(const nlohmann::json& body, const char* key);
// body[key] as true or false.
bool flag_of(const nlohmann::json& body, const char* key);

// The JSON answer every call gives, never cached.
void answer(httplib::Response& res, int status, const nlohmann::json& body);

class OperatorServer {
 public:
  using Call = std::function<nlohmann::json(const nlohmann::json&)>;

  // Binds at once, and takes its token; throws std::runtime_error "ROLE: cannot listen on
  // ADDR:PORT" when it cannot. `role` ("console", "annotate") names it to the operator and in
  // the token file's name; `assets` are the only files it serves; `threads` its pool, behind
  // the door on the loopback.
  OperatorServer(const ListenSettings& settings, const std::string& role,
                 std::span<const PageAsset> assets, std::size_t threads, DoorLimits limits = {});
  ~OperatorServer();
  OperatorServer(const OperatorServer&) = delete;
  OperatorServer& operator=(const OperatorServer&) = delete;

  // Serves the routes added so far, on a thread of its own.
  void listen();
  // Stops taking requests, for owners whose routes must not run past their own end.
  void stop();

  // A state-changing call at `path`: the token first, so that without it nothing is read,
  // checked or changed; then `act` on the request's JSON body (none: {}). A Refusal is answered
  // with its status, a std::invalid_argument (the model naming the field) with 400.
  void post(const char* path, const Call& act);
  // A state-changing call the front door answers on its own thread, ahead of every other
  // request and whatever holds the pool: the e-stop. `act` must be quick.
  void urgent(const char* path, const Call& act);
  // A JSON read at `path`, behind may_read.
  void read(const char* path, const std::function<nlohmann::json(const httplib::Request&)>& look);
  // A read (status, view, feed) needs the token unless the configuration says not; else 401.
  bool may_read(const httplib::Request& req, httplib::Response& res) const;
  // For the routes of its own kinds (streams, feeds, pictures).
  httplib::Server& http() { return *server_; }

  int port() const { return port_; }
  const FrontDoor& door() const { return door_; }
  std::string url() const;
  const std::string& token() const { return token_; }
  const std::string& token_where() const { return token_where_; }

 private:
  ListenSettings settings_;
  std::string role_;
  FrontDoor door_;
  std::unique_ptr<httplib::Server> server_;
  int port_ = 0;
  int pool_port_ = 0;  // the server behind the door, on the loopback
  std::string token_;
  std::string token_where_;
  std::thread listener_;
};

}  // namespace rgbt::op
