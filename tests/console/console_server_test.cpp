// The console's server on loopback, without a flow running: who it refuses and with which status
// (docs/console.md, "Security"), and that what it allows works. One server per test executable.
#include <gtest/gtest.h>

#include <filesystem>
#include <thread>

#include "facecap/console/console_server.h"
#include "facecap/console/served_files.h"
#include "facecap/core/file_io.h"
#include "facecap/core/rig.h"
#include "facecap/session/plan.h"
#include "facecap/sim/virtual_rig.h"
#include "test_support.h"
// Last: it includes <resolv.h>, whose `_res` macro breaks Eigen's headers included after it.
#include <httplib.h>

namespace facecap::console {
namespace {
namespace fs = std::filesystem;

// A new session of the quick plan, and the console over it on a free port.
class ConsoleServerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { world_ = new World(); }
  static void TearDownTestSuite() {
    delete world_;
    world_ = nullptr;
  }

  struct World {
    test::ScratchDir dir{"console_server"};
    std::unique_ptr<session::SessionStore> store;
    EventHub events;
    std::unique_ptr<WebFrontEnd> front;
    OperatorLock lock;
    LandmarkEditor landmarks;
    std::unique_ptr<ConsoleServer> server;
    std::thread serving;

    World() {
      session::SessionStart start;
      start.subject = "S001";
      start.operator_name = "tester";
      start.plan_text = session::builtin_plan_text("quick");
      store = std::make_unique<session::SessionStore>(dir / "session", start);
      front = std::make_unique<WebFrontEnd>(events, *store, "en");
      fs::create_directories(dir / "model");
      write_file_atomic(dir / "model" / "model.json", "{}");
      write_file_atomic(dir / "secret.txt", "outside");
      ConsoleServerOptions options;
      options.port = 0;
      options.session_dir = dir / "session";
      options.model_dir = dir / "model";
      options.web_dir = console_web_dir();
      options.max_body_bytes = 4096;
      server = std::make_unique<ConsoleServer>(options, ConsoleServices{&events, front.get(), store.get(), nullptr,
                                                                        &landmarks, &lock});
      serving = std::thread([this] { server->run(); });
    }
    ~World() {
      server->stop();
      serving.join();
    }
  };

  static httplib::Client client() {
    httplib::Client c("127.0.0.1", world_->server->port());
    c.set_read_timeout(std::chrono::seconds(10));
    return c;
  }
  static httplib::Headers with_token(httplib::Headers more = {}) {
    more.emplace(kTokenHeader, world_->server->token());
    return more;
  }
  static int get(const std::string& path, const httplib::Headers& headers) {
    auto r = client().Get(path.c_str(), headers);
    return r ? r->status : -1;
  }
  static int post(const std::string& path, const httplib::Headers& headers, const std::string& body) {
    auto r = client().Post(path.c_str(), headers, body, "application/json");
    return r ? r->status : -1;
  }

  static World* world_;
};
ConsoleServerTest::World* ConsoleServerTest::world_ = nullptr;

TEST_F(ConsoleServerTest, WithTheTokenThePageTheStateAndSessionFilesAreServed) {
  EXPECT_EQ(get("/", with_token()), 200);
  EXPECT_EQ(get("/web/console.js", with_token()), 200);
  EXPECT_EQ(get("/files/session/session.json", with_token()), 200);
  EXPECT_EQ(get("/files/model/model.json", with_token()), 200);
  auto r = client().Get("/api/state", with_token());
  ASSERT_TRUE(r);
  EXPECT_EQ(nlohmann::json::parse(r->body)["progress"]["total"], 4);  // the quick plan's takes
}

TEST_F(ConsoleServerTest, NoTokenOrAWrongOneIs401) {
  EXPECT_EQ(get("/", {}), 401);
  EXPECT_EQ(get("/files/session/session.json", {}), 401);
  EXPECT_EQ(get("/api/state", {{kTokenHeader, std::string(32, '0')}}), 401);
  EXPECT_EQ(get("/api/state", {{"Cookie", std::string(kTokenCookie) + "=nottheone"}}), 401);
  EXPECT_EQ(post("/api/action", {}, R"({"action":"take"})"), 401);
}

TEST_F(ConsoleServerTest, TheTokenUrlSetsAStrictHttpOnlyCookieThatThenServes) {
  httplib::Client c = client();
  auto r = c.Get(("/?token=" + world_->server->token()).c_str());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 303);
  EXPECT_EQ(r->get_header_value("Location"), "/");  // the token leaves the address bar
  const std::string cookie = r->get_header_value("Set-Cookie");
  EXPECT_NE(cookie.find("HttpOnly"), std::string::npos);
  EXPECT_NE(cookie.find("SameSite=Strict"), std::string::npos);
  const std::string pair = cookie.substr(0, cookie.find(';'));
  EXPECT_EQ(get("/api/state", {{"Cookie", pair}}), 200);
}

TEST_F(ConsoleServerTest, AForeignHostIs403EvenWithTheToken) {
  // DNS rebinding: evil.example resolved to 127.0.0.1 reaches the port with its own name.
  EXPECT_EQ(get("/api/state", with_token({{"Host", "evil.example:" + std::to_string(world_->server->port())}})), 403);
  EXPECT_EQ(get("/api/state", with_token({{"Host", "127.0.0.1:1"}})), 403);
  EXPECT_EQ(get("/api/state", with_token({{"Host", "localhost:" + std::to_string(world_->server->port())}})), 200);
}

TEST_F(ConsoleServerTest, AForeignOriginIs403EvenWithTheToken) {
  EXPECT_EQ(post("/api/operator", with_token({{"Origin", "http://evil.example"}}), R"({"claim":true})"), 403);
  EXPECT_EQ(get("/api/state", with_token({{"Origin", "null"}})), 403);
  const std::string own = "http://127.0.0.1:" + std::to_string(world_->server->port());
  EXPECT_EQ(get("/api/state", with_token({{"Origin", own}})), 200);
}

TEST_F(ConsoleServerTest, PathsOutOfTheServedFoldersAre403AndMissingFiles404) {
  for (const char* path : {"/files/session/../secret.txt", "/files/session/takes/../../secret.txt",
                           "/files/session/%2e%2e/secret.txt", "/files/session/.incoming/x", "/web/../../CMakeLists.txt"})
    EXPECT_EQ(get(path, with_token()), 403) << path;
  EXPECT_EQ(get("/files/session/nothing.png", with_token()), 404);
  // A symbolic link inside the session that leads out of it serves nothing.
  fs::create_symlink(world_->dir / "secret.txt", world_->dir / "session" / "link.txt");
  EXPECT_EQ(get("/files/session/link.txt", with_token()), 404);
}

TEST_F(ConsoleServerTest, ABodyOverTheLimitIs413AndGarbageIs422) {
  const std::string client = "c-oversize";
  ASSERT_EQ(post("/api/operator", with_token({{kClientHeader, client}}), R"({"claim":true})"), 200);
  const std::string big = R"({"points":")" + std::string(8000, 'x') + R"("})";
  EXPECT_EQ(post("/api/landmarks/neutral", with_token({{kClientHeader, client}}), big), 413);
  EXPECT_EQ(post("/api/action", with_token({{kClientHeader, client}}), "not json"), 422);
  EXPECT_EQ(post("/api/operator", with_token({{kClientHeader, client}}), R"({"claim":false})"), 200);
}

TEST_F(ConsoleServerTest, ASecondOperatorCannotTakeTheRigOrDriveIt) {
  ASSERT_EQ(post("/api/operator", with_token({{kClientHeader, "first"}}), R"({"claim":true})"), 200);
  EXPECT_EQ(post("/api/operator", with_token({{kClientHeader, "second"}}), R"({"claim":true})"), 409);
  EXPECT_EQ(post("/api/action", with_token({{kClientHeader, "second"}}), R"({"action":"take"})"), 409);
  EXPECT_EQ(post("/api/landmarks/neutral", with_token({{kClientHeader, "second"}}), R"({"points":[]})"), 409);
  // The holder may act, but only what the flow asks for: it has not started, so "take" does not fit.
  EXPECT_EQ(post("/api/action", with_token({{kClientHeader, "first"}}), R"({"action":"take"})"), 409);
  EXPECT_EQ(post("/api/operator", with_token({{kClientHeader, "first"}}), R"({"claim":false})"), 200);
  EXPECT_EQ(post("/api/operator", with_token({{kClientHeader, "second"}}), R"({"claim":true})"), 200);
  EXPECT_EQ(post("/api/operator", with_token({{kClientHeader, "second"}}), R"({"claim":false})"), 200);
}

TEST_F(ConsoleServerTest, TheEventStreamStartsWithTheState) {
  httplib::Client c = client();
  std::string received;
  // The stream never ends by itself: the receiver stops reading once it has the first event.
  c.Get("/api/events", with_token(), [&](const char* data, std::size_t n) {
    received.append(data, n);
    return received.find("\n\n") == std::string::npos;
  });
  EXPECT_EQ(received.rfind("id: ", 0), 0u) << received;
  EXPECT_NE(received.find("event: state"), std::string::npos) << received;
  EXPECT_NE(received.find("\"phase\":\"starting\""), std::string::npos) << received;
}

// The command's bad flags and a port it cannot have: one line on stderr and the documented exit
// code (docs/errors.md), never a crash or a hang.
TEST_F(ConsoleServerTest, TheCommandRefusesABadPortAndATakenOne) {
  sim::SimOptions sim_options;
  sim_options.rig.set_camera_size(160, 128);
  write_rig_file(sim::VirtualRig(sim_options).rig(), world_->dir / "rig.yaml");
  const std::string uri = "sim://rig?size=160x128";
  std::vector<std::string> args = {"console", "--plan", "quick", "--rig", (world_->dir / "rig.yaml").string(),
                                   "--camera", uri, "--rangefinder", uri, "--session", (world_->dir / "cli").string(),
                                   "--subject", "S001", "--port", "70000"};
  auto r = test::run_facecap(args, 60);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
  args.back() = std::to_string(world_->server->port());  // this test's own console holds it
  r = test::run_facecap(args, 60);
  EXPECT_EQ(r.exit_code, 4) << r.err;
  EXPECT_EQ(r.err_lines().size(), 1u) << r.err;
}

}  // namespace
}  // namespace facecap::console
