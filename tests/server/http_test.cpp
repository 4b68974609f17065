// gmi serve's HTTP layer over a real loopback socket (server/http.hpp): raw request lines reach the
// service undecoded (traversal refused), httplib's own refusals carry the JSON error body, and a
// stalled client holds up nobody.

#include "gmi/server/http.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "gmi/core/error.hpp"
#include "gmi/gen/family.hpp"
#include "gmi/interp/builder.hpp"
#include "gmi/interp/manifest.hpp"
#include "gmi/server/limits.hpp"
#include "reach_family.hpp"
#include "test_paths.hpp"

namespace {

std::shared_ptr<const gmi::Model> small_model() {
  static const std::shared_ptr<const gmi::Model> m = [] {
    gmi::gen::ReachSettings rs;
    rs.samples = 6;
    rs.seed = 5;
    const gmi::SampleSet samples = gmi::test::reach_family_samples("http_family", rs);
    gmi::SilentProgress quiet;
    gmi::BuildSettings bs = gmi::BuildSettings::from(samples.manifest);
    bs.variogram.p.fixed = gmi::geostat::VariogramShape::stable(1.5);
    return gmi::build_model(samples, bs, quiet);
  }();
  return m;
}

// A server on a free loopback port with a page folder, running in a thread for one test.
struct RunningServer {
  gmi::test::ScratchDir dir{"http_page"};
  std::unique_ptr<gmi::server::HttpServer> http;
  std::thread thread;
  explicit RunningServer(int read_timeout_s = 5) {
    std::filesystem::create_directories(dir.path / "page");
    std::ofstream(dir.path / "page" / "index.html") << "<!doctype html>page";
    std::ofstream(dir.path / "secret.txt") << "SECRET";
    auto service = std::make_shared<gmi::server::Service>(small_model(), dir.path / "page");
    gmi::server::HttpSettings s;
    s.port = 0;
    s.threads = 2;
    s.read_timeout_s = read_timeout_s;
    http = std::make_unique<gmi::server::HttpServer>(service, s);
    thread = std::thread([this] { http->run(); });
  }
  ~RunningServer() {
    http->stop();
    thread.join();
  }
};

int connect_to(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  // The listening socket exists from the constructor on (bound and listening), so this succeeds
  // even before run() accepts.
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  timeval tv{10, 0};  // a test that would hang fails after 10 s instead
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  return fd;
}

// Sends `request` as it is and returns the whole response (the server closes: Connection: close).
std::string raw_exchange(int port, const std::string& request) {
  const int fd = connect_to(port);
  if (fd < 0) return "connect failed";
  std::size_t sent = 0;
  while (sent < request.size()) {
    const ssize_t n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;
    sent += static_cast<std::size_t>(n);
  }
  // Read until the body announced by Content-Length is complete (the server may keep the
  // connection open after an error reply until its read timeout) or the server closes.
  std::string out;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
    const std::size_t head = out.find("\r\n\r\n");
    const std::size_t cl = out.find("Content-Length: ");
    if (head != std::string::npos && cl != std::string::npos && cl < head &&
        out.size() >= head + 4 + std::stoul(out.substr(cl + 16)))
      break;
  }
  ::close(fd);
  return out;
}

std::string get(int port, const std::string& target) {
  return raw_exchange(
      port, "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
}

int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.1 ", 0) != 0) return -1;
  return std::stoi(response.substr(9, 3));
}

std::string body_of(const std::string& response) {
  const std::size_t p = response.find("\r\n\r\n");
  return p == std::string::npos ? "" : response.substr(p + 4);
}

TEST(ServerHttp, ServesTheApiAndThePage) {
  RunningServer s;
  const std::string model = get(s.http->port(), "/api/model");
  ASSERT_EQ(status_of(model), 200) << model;
  EXPECT_EQ(nlohmann::json::parse(body_of(model))["samples"], 6);
  const std::string page = get(s.http->port(), "/");
  ASSERT_EQ(status_of(page), 200);
  EXPECT_EQ(body_of(page), "<!doctype html>page");
  const std::string body = "{\"control\": [100, 100]}";
  const std::string synth =
      raw_exchange(s.http->port(),
                   "POST /api/synthesize HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                   "Content-Type: application/json\r\nContent-Length: " +
                       std::to_string(body.size()) + "\r\n\r\n" + body);
  ASSERT_EQ(status_of(synth), 200) << synth.substr(0, 300);
  EXPECT_GT(nlohmann::json::parse(body_of(synth))["frames"].get<int>(), 10);
  EXPECT_EQ(s.http->url(), "http://127.0.0.1:" + std::to_string(s.http->port()) + "/");
}

TEST(ServerHttp, TraversalInTheRawRequestLineIsRefused) {
  RunningServer s;
  for (const char* target : {"/../../etc/passwd", "/../secret.txt", "/%2e%2e/secret.txt",
                             "/%2e%2e%2f%2e%2e%2fetc%2fpasswd", "/..%5csecret.txt",
                             "/..\\secret.txt", "/%00", "/./../secret.txt"}) {
    SCOPED_TRACE(target);
    const std::string r = get(s.http->port(), target);
    const int status = status_of(r);
    EXPECT_GE(status, 400) << r;
    EXPECT_LT(status, 500) << r;
    EXPECT_EQ(r.find("SECRET"), std::string::npos);
    EXPECT_EQ(r.find("root:"), std::string::npos);
  }
}

TEST(ServerHttp, OversizedAndMalformedRequestsGetJsonErrors) {
  RunningServer s(1);  // httplib holds a refused connection until the read timeout
  // A body larger than the limit, announced by its length: refused before it is read.
  const std::string big =
      raw_exchange(s.http->port(),
                   "POST /api/synthesize HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                   "Content-Length: " +
                       std::to_string(gmi::server::limits::kMaxBodyBytes + 1) + "\r\n\r\n{");
  EXPECT_EQ(status_of(big), 413) << big;
  EXPECT_EQ(nlohmann::json::parse(body_of(big))["error"]["field"], "body");
  const std::string bad =
      raw_exchange(s.http->port(),
                   "POST /api/weights HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                   "Content-Length: 5\r\n\r\n{nope");
  EXPECT_EQ(status_of(bad), 400) << bad;
  EXPECT_EQ(nlohmann::json::parse(body_of(bad))["error"]["field"], "body");
  const std::string garbage = raw_exchange(s.http->port(), "NONSENSE\r\n\r\n");
  EXPECT_EQ(status_of(garbage), 400) << garbage;
}

TEST(ServerHttp, AStalledClientHoldsUpNobody) {
  RunningServer s(1);
  // Two clients send half a request and stall: they occupy both worker threads until the read
  // timeout (1 s) drops them; a third, normal client is then answered.
  const int a = connect_to(s.http->port()), b = connect_to(s.http->port());
  ASSERT_GE(a, 0);
  ASSERT_GE(b, 0);
  ::send(a, "GET /api/mo", 11, MSG_NOSIGNAL);
  ::send(b, "POST /api/weights HTTP/1.1\r\nContent-Length: 100\r\n\r\n{", 51, MSG_NOSIGNAL);
  const std::string r = get(s.http->port(), "/api/model");
  EXPECT_EQ(status_of(r), 200) << r.substr(0, 200);
  ::close(a);
  ::close(b);
}

TEST(ServerHttp, StopBeforeRunIsNotLost) {
  auto service = std::make_shared<gmi::server::Service>(small_model());
  gmi::server::HttpSettings settings;
  settings.port = 0;
  gmi::server::HttpServer http(service, settings);
  http.stop();
  std::thread t([&] { http.run(); });  // returns at once instead of serving forever
  t.join();
  // And a server stopped right after its thread starts stops too.
  gmi::server::HttpServer again(service, settings);
  std::thread u([&] { again.run(); });
  again.stop();
  u.join();
}

TEST(ServerHttp, SettingsAreValidated) {
  gmi::server::HttpSettings s;
  s.threads = 0;
  EXPECT_THROW(s.validate(), gmi::Error);
  s = {};
  s.port = 70000;
  EXPECT_THROW(s.validate(), gmi::Error);
  EXPECT_TRUE(gmi::server::is_loopback("127.0.0.1"));
  EXPECT_TRUE(gmi::server::is_loopback("::1"));
  EXPECT_FALSE(gmi::server::is_loopback("0.0.0.0"));
}

}  // namespace
