// The rooms' front door through real sockets: request heads read, calls relayed with their bodies
// one to a connection, in pieces and after a client shuts its side, a stranger's request relayed
// whole and alone, an urgent call answered while every request thread is busy, a
// stranger's idle or trickling connection closed, the quietest stranger giving way at the cap, and
// heads it will not relay refused.
#include "operator/http/front_door.h"

#include <gtest/gtest.h>

#include <chrono>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "operator/http/operator_server.h"
#include "rt/monotonic_clock.h"
#include "tests/unit/operator/http_peer.h"

// Last: it brings <resolv.h>, whose `_res` macro would rewrite Eigen's parameters of that name.
#include <httplib.h>

namespace rgbt::op {
namespace {

const std::string token = "door-token-0123456789";

// A room with a slow read, an echo and an urgent call, behind its door.
struct Room {
  explicit Room(DoorLimits limits = {}, std::size_t threads = 4) {
    ListenSettings settings;
    settings.port = ListenSettings::any_free_port;
    settings.token = token;
    server = std::make_unique<OperatorServer>(settings, "test", std::span<const PageAsset>{},
                                              threads, limits);
    server->read("/api/slow", [](const httplib::Request&) {
      std::this_thread::sleep_for(1500ms);
      return nlohmann::json{{"slow", true}};
    });
    server->post("/api/echo", [](const nlohmann::json& body) { return body; });
    server->urgent("/api/urgent", [](const nlohmann::json&) {
      return nlohmann::json{{"urgent", true}};
    });
    server->listen();
  }
  int port() const { return server->port(); }
  const FrontDoor& door() const { return server->door(); }
  std::unique_ptr<OperatorServer> server;
};

// The door sees connections a moment after they are made.
bool settles(const std::function<bool()>& condition) {
  for (int k = 0; k < 200 && !condition(); ++k) std::this_thread::sleep_for(5ms);
  return condition();
}

TEST(FrontDoor, ReadsARequestHead) {
  RequestHead head;
  ASSERT_TRUE(parse_request_head(
      "POST /api/estop?x=1&token=abc HTTP/1.1\r\nHost: h\r\ncontent-length: 12\r\n"
      "Authorization: Bearer s3cret\r\n\r\n",
      head));
  EXPECT_EQ(head.method, "POST");
  EXPECT_EQ(head.path, "/api/estop");
  EXPECT_EQ(head.query_token, "abc");
  EXPECT_EQ(head.bearer, "s3cret");
  EXPECT_EQ(head.content_length, 12u);
  EXPECT_FALSE(head.chunked);
  EXPECT_TRUE(parse_request_head("GET / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n", head));
  EXPECT_TRUE(head.chunked);
  for (const char* bad :
       {"GET /\r\n\r\n", "GET / SPDY/3\r\n\r\n", "GET / HTTP/1.1\r\nNoColon\r\n\r\n",
        "GET / HTTP/1.1\r\nContent-Length: 12x\r\n\r\n",
        "GET / HTTP/1.1\r\nContent-Length: -1\r\n\r\n",
        "GET / HTTP/1.1\r\nContent-Length: 1\r\nContent-Length: 2\r\n\r\n",  // which one?
        "GET / HTTP/1.1\r\nContent\rLength: 2\r\n\r\n"})
    EXPECT_FALSE(parse_request_head(bad, head)) << bad;
}

// Each request goes to the server alone, with Connection: close, so no request thread waits on a
// kept-alive connection; the answer says so and the connection closes after it.
TEST(FrontDoor, RelaysCallsWithTheirBodiesOneToAConnection) {
  Room room;
  for (const std::string body : {R"({"n":1})", R"({"n":22})"}) {
    Peer peer(room.port());
    ASSERT_TRUE(peer.connected());
    ASSERT_TRUE(peer.send(request("POST /api/echo", token, body)));
    const std::string answer = peer.answer();
    EXPECT_EQ(status_in(answer), 200) << answer;
    EXPECT_NE(answer.find("Connection: close"), std::string::npos) << answer;
    EXPECT_EQ(answer.substr(answer.size() - body.size()), body);
    EXPECT_TRUE(peer.closed_within(500ms));
  }
  Peer peer(room.port());
  // A request in pieces, its head split and its body after a pause, goes across whole.
  const std::string split = request("POST /api/echo", token, R"({"n":3})");
  ASSERT_TRUE(peer.send(split.substr(0, 20)));
  std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(peer.send(split.substr(20, split.size() - 27)));
  std::this_thread::sleep_for(20ms);
  ASSERT_TRUE(peer.send(split.substr(split.size() - 7)));
  const std::string whole = peer.answer();
  EXPECT_EQ(status_in(whole), 200) << whole;
  EXPECT_EQ(whole.substr(whole.size() - 7), R"({"n":3})");
  // A client that shuts its side after its request still gets the answer.
  Peer scripted(room.port());
  ASSERT_TRUE(scripted.send(request("POST /api/echo", token, R"({"n":6})")));
  scripted.done_sending();
  const std::string after_shut = scripted.answer();
  EXPECT_EQ(status_in(after_shut), 200) << after_shut;
  // A stranger's request goes across whole, its body after a pause too, alone on its own
  // connection to the server, which then closes.
  Peer stranger(room.port());
  const std::string asked = request("POST /api/echo", "", R"({"n":5})");
  ASSERT_TRUE(stranger.send(asked.substr(0, asked.size() - 3)));
  std::this_thread::sleep_for(50ms);
  ASSERT_TRUE(stranger.send(asked.substr(asked.size() - 3)));
  const std::string refused = stranger.answer();
  EXPECT_EQ(status_in(refused), 401) << refused;
  EXPECT_NE(refused.find("Connection: close"), std::string::npos) << refused;
  EXPECT_TRUE(stranger.closed_within(500ms));
}

TEST(FrontDoor, AnswersAnUrgentCallWhileEveryRequestThreadIsBusy) {
  Room room({}, 2);
  std::vector<std::thread> slow;
  for (int k = 0; k < 3; ++k) {  // more than the pool's two threads
    slow.emplace_back([&room] {
      Peer peer(room.port());
      peer.send(request("GET /api/slow", token));
      peer.answer(3000ms);
    });
  }
  std::this_thread::sleep_for(200ms);
  Peer peer(room.port());
  const std::int64_t asked = rt::monotonic_ns();
  ASSERT_TRUE(peer.send(request("POST /api/urgent", token)));
  const std::string answer = peer.answer();
  const double waited_ms = static_cast<double>(rt::monotonic_ns() - asked) / 1e6;
  EXPECT_EQ(status_in(answer), 200) << answer;
  EXPECT_NE(answer.find(R"({"urgent":true})"), std::string::npos);
  // The slow reads hold the pool for 1.5 s (and the third waits behind them): the urgent call
  // does not wait for them.
  EXPECT_LT(waited_ms, 500.0);
  Peer stranger(room.port());
  ASSERT_TRUE(stranger.send(request("POST /api/urgent?token=" + token)));
  EXPECT_EQ(status_in(stranger.answer()), 401);  // the token in the query is for views only
  for (std::thread& t : slow) t.join();
}

TEST(FrontDoor, ClosesAStrangersIdleOrTricklingConnectionButNotATokenHolders) {
  DoorLimits limits;
  limits.request_ms = 300;
  limits.idle_ms = 600;
  Room room(limits);
  Peer idle(room.port());
  Peer trickling(room.port());
  // A token holder's answer that takes 1.5 s, past both limits, with nothing moving meanwhile.
  Peer holder(room.port());
  ASSERT_TRUE(holder.send(request("GET /api/slow", token)));
  std::thread trickle([&trickling] {
    for (const char c : std::string("GET /api/slow HTTP/1.1\r\n")) {
      if (!trickling.send(std::string(1, c))) return;
      std::this_thread::sleep_for(50ms);
    }
  });
  EXPECT_TRUE(trickling.closed_within(1000ms));
  EXPECT_TRUE(idle.closed_within(1000ms));
  trickle.join();
  const std::string slow = holder.answer(3000ms);
  EXPECT_EQ(status_in(slow), 200) << slow;
  EXPECT_NE(slow.find(R"({"slow":true})"), std::string::npos) << slow;
}

TEST(FrontDoor, TheQuietestStrangerGivesWayAtTheCap) {
  DoorLimits limits;
  limits.unauthenticated = 4;
  Room room(limits);
  std::vector<std::unique_ptr<Peer>> strangers;
  for (int k = 0; k < 6; ++k) {
    strangers.push_back(std::make_unique<Peer>(room.port()));
    const std::size_t expected = std::min<std::size_t>(k + 1, 4);
    EXPECT_TRUE(settles([&] {
      return room.door().open_connections() == expected &&
             room.door().unauthenticated_connections() == expected;
    })) << k;
  }
  EXPECT_TRUE(strangers[0]->closed_within(500ms));
  EXPECT_TRUE(strangers[1]->closed_within(500ms));
  // The newest get their answers, and the operator with the token gets in past them.
  ASSERT_TRUE(strangers[5]->send(request("POST /api/echo", "", "{}")));
  EXPECT_EQ(status_in(strangers[5]->answer()), 401);
  Peer operator_peer(room.port());
  ASSERT_TRUE(operator_peer.send(request("POST /api/urgent", token)));
  EXPECT_EQ(status_in(operator_peer.answer()), 200);
}

TEST(FrontDoor, RefusesAnOverlongHeadAndAChunkedBody) {
  Room room;
  Peer overlong(room.port());
  overlong.send("GET / HTTP/1.1\r\nX-Pad: " + std::string(9000, 'a') + "\r\n\r\n");
  EXPECT_EQ(status_in(overlong.answer()), 431);
  Peer chunked(room.port());
  chunked.send("POST /api/echo HTTP/1.1\r\nAuthorization: Bearer " + token +
               "\r\nTransfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n");
  EXPECT_EQ(status_in(chunked.answer()), 501);
  Peer garbage(room.port());
  garbage.send("\x16\x03\x01 hello\r\n\r\n");
  EXPECT_EQ(status_in(garbage.answer()), 400);
}

}  // namespace
}  // namespace rgbt::op
