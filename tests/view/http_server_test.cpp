// `cotrack view`'s server on loopback: it answers the runs' files byte for byte, the runs'
// metadata, and nothing outside its allow-list, whatever the path says.

#include "cotrack/view/http_server.hpp"

#include <gtest/gtest.h>

#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "cli/cli_support.hpp"
#include "cotrack/error.hpp"
#include "cotrack/io/scenario_file.hpp"
#include "support/text_files.hpp"

namespace cotrack::view {
namespace {

namespace fs = std::filesystem;
namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;
using cotrack::testing::slurp;
using cotrack::testing::write_text;



constexpr const char* kSecret = "TOP-SECRET-outside-the-run";

/// A run folder (trajectory.csv, summary.json, scenario.yaml with an override), a file next
/// to it that must never be served, a symbolic link to that file inside it, and a web folder.
class Server : public ::testing::Test {
 protected:
  void SetUp() override {
    run_ = tmp_.path() / "paper";
    web_ = tmp_.path() / "web";
    fs::create_directories(run_);
    fs::create_directories(web_ / "assets");
    write_text(tmp_.path() / "secret.txt", kSecret);
    write_text(run_ / "trajectory.csv", "t,robot,x,y,theta,v,omega\n0,0,0,-6.25,0,4,0.8\n0,1,-0.33,-0.4,-0.5,1,0\n");
    write_text(run_ / "summary.json", R"({"engine": "simulator", "scenario": "paper", "num_robots": 4})");
    write_text(run_ / "scenario.yaml",
          scenario_yaml(read_scenario_file(COTRACK_SOURCE_DIR "/scenarios/paper.yaml"), "paper.yaml",
                        {"controller.period=0.1"}));
    write_text(run_ / ".hidden", kSecret);
    fs::create_symlink(tmp_.path() / "secret.txt", run_ / "link.txt");
    write_text(web_ / "index.html", "<!doctype html><title>v</title>");
    write_text(web_ / "viewer.js", "console.log(1)");
    write_text(web_ / "assets" / "a.css", "body{}");
    server_ = std::make_unique<ViewServer>(catalog_runs({run_}),
                                           ServerOptions{.address = "127.0.0.1", .port = 0, .web_root = web_});
    thread_ = std::thread([this] { server_->run(); });
  }
  void TearDown() override {
    server_->stop();
    thread_.join();
  }

  struct Reply {
    unsigned status = 0;
    std::string body;
    std::string type;
    std::string length;
  };

  /// One request on a fresh connection; `target` goes on the wire exactly as given.
  Reply get(const std::string& target, http::verb verb = http::verb::get, const std::string& host = "127.0.0.1") {
    asio::io_context io;
    beast::tcp_stream stream(io);
    stream.expires_after(std::chrono::seconds(10));
    stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server_->port()));
    http::request<http::empty_body> req{verb, target, 11};
    req.set(http::field::host, host + ":" + std::to_string(server_->port()));
    req.keep_alive(false);
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response_parser<http::string_body> parser;
    parser.body_limit(1 << 24);
    if (verb == http::verb::head) parser.skip(true);
    http::read(stream, buffer, parser);
    const auto& res = parser.get();
    return {res.result_int(), res.body(), std::string(res[http::field::content_type]),
            std::string(res[http::field::content_length])};
  }

  cotrack::testing::TempDir tmp_;
  fs::path run_, web_;
  std::unique_ptr<ViewServer> server_;
  std::thread thread_;
};

TEST_F(Server, ServesTheRunsFilesByteForByte) {
  const Reply r = get("/api/runs/0/files/trajectory.csv");
  EXPECT_EQ(r.status, 200u);
  EXPECT_EQ(r.body, slurp(run_ / "trajectory.csv"));
  EXPECT_EQ(r.type, "text/csv; charset=utf-8");
  const Reply y = get("/api/runs/0/files/scenario.yaml");
  EXPECT_EQ(y.body, slurp(run_ / "scenario.yaml"));
}

TEST_F(Server, ServesTheWebFolder) {
  EXPECT_EQ(get("/").body, slurp(web_ / "index.html"));
  EXPECT_EQ(get("/index.html").body, slurp(web_ / "index.html"));
  EXPECT_EQ(get("/viewer.js").type, "text/javascript; charset=utf-8");
  EXPECT_EQ(get("/assets/a.css").body, "body{}");
  EXPECT_EQ(get("/assets%2Fa.css").body, "body{}");  // the decoded path is the one looked up
  EXPECT_EQ(get("/viewer.js?v=3").body, "console.log(1)");
}

TEST_F(Server, ListsTheRunsWithTheScenarioAsItRan) {
  const Reply r = get("/api/runs");
  ASSERT_EQ(r.status, 200u);
  const nlohmann::json runs = nlohmann::json::parse(r.body);
  ASSERT_EQ(runs.size(), 1u);
  EXPECT_EQ(runs[0]["kind"], "run");
  EXPECT_EQ(runs[0]["label"], "paper");
  std::vector<std::string> names;
  for (const auto& f : runs[0]["files"]) names.push_back(f["name"]);
  // The hidden file and the link out of the folder are not listed (nor served, below).
  EXPECT_EQ(names, (std::vector<std::string>{"scenario.yaml", "summary.json", "trajectory.csv"}));
  const Scenario paper = load_scenario_file(COTRACK_SOURCE_DIR "/scenarios/paper.yaml");
  const nlohmann::json& sc = runs[0]["meta"]["scenario"];
  EXPECT_EQ(sc["period_s"].get<double>(), 0.1);  // the override, as it ran
  ASSERT_EQ(sc["robots"].size(), paper.robots.size());
  for (std::size_t i = 0; i < paper.robots.size(); ++i) {
    EXPECT_EQ(sc["robots"][i]["id"].get<int>(), paper.robots[i].id);
    EXPECT_EQ(sc["robots"][i]["offset"][0].get<double>(), paper.robots[i].offset.px);
    EXPECT_EQ(sc["robots"][i]["offset"][1].get<double>(), paper.robots[i].offset.py);
    EXPECT_EQ(sc["robots"][i]["pose"][2].get<double>(), paper.robots[i].initial_pose.theta);  // -pi/6 evaluated
  }
  ASSERT_EQ(sc["edges"].size(), paper.graph.edges().size());
  for (std::size_t e = 0; e < paper.graph.edges().size(); ++e) {
    EXPECT_EQ(sc["edges"][e][0].get<int>(), paper.graph.edges()[e].from);
    EXPECT_EQ(sc["edges"][e][1].get<int>(), paper.graph.edges()[e].to);
  }
}

TEST_F(Server, NothingOutsideTheAllowList) {
  const std::vector<std::string> attempts = {
      "/api/runs/0/files/../secret.txt",
      "/api/runs/0/files/..%2Fsecret.txt",
      "/api/runs/0/files/%2e%2e%2fsecret.txt",
      "/api/runs/0/files/%2E%2E/secret.txt",
      "/api/runs/0/files/link.txt",
      "/api/runs/0/files/.hidden",
      "/api/runs/0/files/" + (tmp_.path() / "secret.txt").string(),
      "/api/runs/0/files/%2F" + (tmp_.path() / "secret.txt").string().substr(1),
      "/api/runs/1/files/trajectory.csv",
      "/api/runs/../files/trajectory.csv",
      "/../secret.txt",
      "/..%2fsecret.txt",
      "/%2e%2e/%2e%2e/%2e%2e/etc/passwd",
      "/../../../../etc/passwd",
      "//etc/passwd",
      "/web/../secret.txt",
      "/assets/../../secret.txt",
      "/index.html%00.js",
      "/viewer.js%",
      "/viewer.js%zz",
      "/api/runs/0/files/trajectory.csv%00",
      "secret.txt",
      "*",
  };
  for (const std::string& target : attempts) {
    const Reply r = get(target);
    EXPECT_TRUE(r.status == 404u || r.status == 400u) << target << " -> " << r.status;
    EXPECT_EQ(r.body.find(kSecret), std::string::npos) << target;
    EXPECT_EQ(r.body.find("root:"), std::string::npos) << target;
  }
}

TEST_F(Server, RefusesOtherMethodsAndForeignHosts) {
  EXPECT_EQ(get("/", http::verb::post).status, 405u);
  EXPECT_EQ(get("/", http::verb::put).status, 405u);
  EXPECT_EQ(get("/", http::verb::get, "localhost").status, 200u);
  // A name that resolves here through DNS rebinding is not one of ours.
  EXPECT_EQ(get("/api/runs", http::verb::get, "attacker.example").status, 403u);
}

TEST_F(Server, HeadSaysTheLengthWithoutTheBody) {
  const Reply r = get("/api/runs/0/files/trajectory.csv", http::verb::head);
  EXPECT_EQ(r.status, 200u);
  EXPECT_EQ(r.length, std::to_string(fs::file_size(run_ / "trajectory.csv")));
  EXPECT_TRUE(r.body.empty());
}

TEST_F(Server, KeepsAConnectionAliveForSeveralRequests) {
  asio::io_context io;
  beast::tcp_stream stream(io);
  stream.expires_after(std::chrono::seconds(10));
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), server_->port()));
  for (const char* target : {"/viewer.js", "/api/runs/0/files/trajectory.csv", "/nope"}) {
    http::request<http::empty_body> req{http::verb::get, target, 11};
    req.set(http::field::host, "127.0.0.1");
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response<http::string_body> res;
    http::read(stream, buffer, res);
    EXPECT_EQ(res.result_int(), std::string(target) == "/nope" ? 404u : 200u) << target;
  }
}

TEST_F(Server, APortTakenIsAnInputErrorUnlessTheNextFreeOneWillDo) {
  const unsigned short taken = server_->port();
  const ServerOptions same{.address = "127.0.0.1", .port = taken, .web_root = web_};
  try {
    ViewServer second(catalog_runs({run_}), same);
    ADD_FAILURE() << "bound a port already bound";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "--port");
  }
  ServerOptions next = same;
  next.next_free = true;
  ViewServer third(catalog_runs({run_}), next);
  EXPECT_NE(third.port(), taken);
}

TEST(ViewServerWeb, AFolderWithoutIndexHtmlIsAnInputError) {
  cotrack::testing::TempDir tmp;
  fs::create_directories(tmp.path() / "run");
  write_text(tmp.path() / "run" / "trajectory.csv", "t,robot,x,y,theta,v,omega\n");
  try {
    ViewServer s(catalog_runs({tmp.path() / "run"}), ServerOptions{.port = 0, .web_root = tmp.path() / "nothing"});
    ADD_FAILURE();
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().key, "--web");
  }
}

TEST(PercentDecode, EscapesAndMalformedOnes) {
  EXPECT_EQ(percent_decode("/a%20b/%2e%2E"), "/a b/..");
  EXPECT_EQ(percent_decode("/plain"), "/plain");
  EXPECT_EQ(percent_decode("%"), std::nullopt);
  EXPECT_EQ(percent_decode("%4"), std::nullopt);
  EXPECT_EQ(percent_decode("ab%4"), std::nullopt);
  EXPECT_EQ(percent_decode("%g0"), std::nullopt);
  EXPECT_EQ(percent_decode("a%00b"), std::nullopt);
}

}  // namespace
}  // namespace cotrack::view
