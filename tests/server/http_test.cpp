// gmi serve's HTTP layer over a real loopback socket (server/http.hpp): raw request lines reach the
// service undecoded (traversal refused), httplib's own refusals carry the JSON error body, a
// stalled, dripping or idle client holds up nobody, and every request's framing is checked before
// its body is read (issue 24's robustness probe).

#include "gmi/server/http.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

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
  explicit RunningServer(int read_timeout_s = 5)
      : RunningServer([read_timeout_s](gmi::server::HttpSettings& s) {
          s.read_timeout_s = read_timeout_s;
        }) {}
  // `adjust` changes the test's settings (2 threads, a free port) before the server starts.
  explicit RunningServer(const std::function<void(gmi::server::HttpSettings&)>& adjust) {
    std::filesystem::create_directories(dir.path / "page");
    std::ofstream(dir.path / "page" / "index.html") << "<!doctype html>page";
    std::ofstream(dir.path / "secret.txt") << "SECRET";
    auto service = std::make_shared<gmi::server::Service>(small_model(), dir.path / "page");
    gmi::server::HttpSettings s;
    s.port = 0;
    s.threads = 2;
    adjust(s);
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

// Sends all of `data` (false when the connection fails first).
bool send_all(int fd, std::string_view data) {
  std::size_t sent = 0;
  while (sent < data.size()) {
    const ssize_t n = ::send(fd, data.data() + sent, data.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) return false;
    sent += static_cast<std::size_t>(n);
  }
  return true;
}

// Reads one response: until the body announced by Content-Length is complete (the server may keep
// the connection open after it) or the server closes, or 10 s pass (connect_to's receive timeout).
// `pending`: bytes read past the previous response on the same connection (pipelining).
std::string read_response(int fd, std::string& pending) {
  std::string out = std::move(pending);
  pending.clear();
  char buf[4096];
  for (;;) {
    const std::size_t head = out.find("\r\n\r\n");
    const std::size_t cl = out.find("Content-Length: ");
    if (head != std::string::npos && cl != std::string::npos && cl < head) {
      const std::size_t end = head + 4 + std::stoul(out.substr(cl + 16));
      if (out.size() >= end) {
        pending = out.substr(end);
        out.resize(end);
        break;
      }
    }
    const ssize_t n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  return out;
}

std::string read_response(int fd) {
  std::string pending;
  return read_response(fd, pending);
}

// Has the server closed `fd` (end of stream or reset) within `timeout_ms`? Data still to read
// (a response) is skipped.
bool closed_by_server(int fd, int timeout_ms) {
  char buf[4096];
  for (;;) {
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return false;
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno == ECONNRESET)) return true;
    if (n < 0 && errno != EAGAIN && errno != EINTR) return true;
  }
}

// Sends `request` as it is and returns the whole response (the server closes: Connection: close).
std::string raw_exchange(int port, const std::string& request) {
  const int fd = connect_to(port);
  if (fd < 0) return "connect failed";
  send_all(fd, request);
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
  RunningServer s(1);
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

// The error field of a JSON error response.
std::string error_field(const std::string& response) {
  const auto j = nlohmann::json::parse(body_of(response), nullptr, false);
  return j.is_discarded() || !j.contains("error") ? "" : j["error"]["field"].get<std::string>();
}

bool has_header(const std::string& response, const std::string& line) {
  const std::size_t head = response.find("\r\n\r\n");
  const std::size_t at = response.find("\r\n" + line + "\r\n");
  return at != std::string::npos && at < head;
}

// A gzip member holding `data` in one stored (uncompressed) deflate block (RFC 1951 3.2.4, RFC
// 1952): a valid Content-Encoding: gzip body without a compressor.
std::string gzip_stored(const std::string& data) {
  std::uint32_t crc = 0xffffffffu;
  for (unsigned char ch : data) {
    crc ^= ch;
    for (int k = 0; k < 8; ++k) crc = (crc >> 1) ^ (0xedb88320u & (0u - (crc & 1u)));
  }
  crc ^= 0xffffffffu;
  auto le = [](std::string& out, std::uint32_t v, int bytes) {
    for (int k = 0; k < bytes; ++k) out += static_cast<char>((v >> (8 * k)) & 0xffu);
  };
  std::string out = {'\x1f', '\x8b', '\x08', '\0', '\0', '\0', '\0', '\0', '\0', '\xff', '\x01'};
  const auto n = static_cast<std::uint32_t>(data.size());
  le(out, n, 2);
  le(out, ~n & 0xffffu, 2);
  out += data;
  le(out, crc, 4);
  le(out, n, 4);
  return out;
}

// Issue 24, item 11: a compressed body is refused before it is read (415), whatever its framing:
// httplib inflated it without bound (0.97 MB of gzip to 1 GB of RSS). A valid gzip body of a
// valid request, which main answered 200.
TEST(ServerHttp, ACompressedBodyIsRefusedBeforeItIsRead) {
  RunningServer s;
  const std::string gz = gzip_stored("{\"control\": [100, 100]}");
  const std::string length =
      "POST /api/weights HTTP/1.1\r\nHost: x\r\nContent-Encoding: gzip\r\n"
      "Content-Length: " + std::to_string(gz.size()) + "\r\n\r\n" + gz;
  std::ostringstream size;
  size << std::hex << gz.size();
  const std::string chunked =
      "POST /api/weights HTTP/1.1\r\nHost: x\r\nContent-Encoding: gzip\r\n"
      "Transfer-Encoding: chunked\r\n\r\n" + size.str() + "\r\n" + gz + "\r\n0\r\n\r\n";
  for (const std::string& request : {length, chunked}) {
    const std::string r = raw_exchange(s.http->port(), request);
    EXPECT_EQ(status_of(r), 415) << r.substr(0, 300);
    EXPECT_EQ(error_field(r), "Content-Encoding") << r.substr(0, 300);
    EXPECT_TRUE(has_header(r, "Connection: close")) << r.substr(0, 300);
  }
  // The same request uncompressed is answered.
  const std::string plain = "{\"control\": [100, 100]}";
  const std::string ok = raw_exchange(
      s.http->port(), "POST /api/weights HTTP/1.1\r\nHost: x\r\nConnection: close\r\n"
                      "Content-Length: " + std::to_string(plain.size()) + "\r\n\r\n" + plain);
  EXPECT_EQ(status_of(ok), 200) << ok.substr(0, 300);
}

// Issue 24, item 11: a chunked body is read no further than the limit: 413 once it passes the
// limit, and the rest is never read (main read the whole 64 MB, then the service said 413).
TEST(ServerHttp, AChunkedBodyOverTheLimitIsNotReadToItsEnd) {
  RunningServer s;
  const int fd = connect_to(s.http->port());
  ASSERT_GE(fd, 0);
  constexpr std::size_t kChunk = 64 * 1024, kTotal = 64u << 20;  // 64 MB in 1024 chunks
  std::atomic<std::size_t> sent{0};
  std::thread sender([&] {
    timeval tv{10, 0};
    ::setsockopt(fd, SOL_SOCKET, SO_SNDTIMEO, &tv, sizeof tv);
    if (!send_all(fd, "POST /api/weights HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n"))
      return;
    const std::string chunk = "10000\r\n" + std::string(kChunk, ' ') + "\r\n";
    while (sent < kTotal && send_all(fd, chunk)) sent += kChunk;
    if (sent == kTotal) send_all(fd, "0\r\n\r\n");
  });
  const std::string r = read_response(fd);
  sender.join();
  ::close(fd);
  EXPECT_EQ(status_of(r), 413) << r.substr(0, 300);
  EXPECT_EQ(error_field(r), "body") << r.substr(0, 300);
  EXPECT_LT(sent.load(), kTotal) << "the server read the whole body";
  // And the server still answers.
  EXPECT_EQ(status_of(get(s.http->port(), "/api/model")), 200);
}

// Issue 24, item 12: a second server on a port in use does not start (main's httplib set
// SO_REUSEPORT, and both listened).
TEST(ServerHttp, ASecondServerCannotListenOnAPortInUse) {
  RunningServer s;
  auto service = std::make_shared<gmi::server::Service>(small_model());
  gmi::server::HttpSettings settings;
  settings.port = s.http->port();
  try {
    gmi::server::HttpServer second(service, settings);
    ADD_FAILURE() << "a second server bound port " << settings.port;
  } catch (const gmi::Error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen there"), std::string::npos) << e.what();
  }
  EXPECT_EQ(status_of(get(s.http->port(), "/api/model")), 200);
}

// Issue 24, item 13: the read deadline covers a whole request (line, headers and body), not each
// read: two clients dripping a header line every 200 ms are cut off at the deadline (1 s here)
// with 408, instead of holding both worker threads as long as they drip (main: 20 s for one
// line every 3 s against a 5 s timeout).
TEST(ServerHttp, ADrippingClientIsCutOffAtTheRequestDeadline) {
  RunningServer s(1);
  constexpr int kLines = 30;  // 6 s of dripping
  std::atomic<int> lines_sent[2] = {0, 0};
  std::string answers[2];
  std::vector<std::thread> drippers;
  for (int k = 0; k < 2; ++k)
    drippers.emplace_back([&, k] {
      const int fd = connect_to(s.http->port());
      if (fd < 0) return;
      send_all(fd, k == 0 ? "GET /api/model HTTP/1.1\r\n"
                          : "POST /api/weights HTTP/1.1\r\nContent-Length: 100\r\n\r\n{");
      for (int line = 0; line < kLines; ++line) {
        pollfd p{fd, POLLIN, 0};
        if (::poll(&p, 1, 200) > 0) break;  // the server answered or closed
        if (!send_all(fd, k == 0 ? "X-Drip: 1\r\n" : " ")) break;
        ++lines_sent[k];
      }
      answers[k] = read_response(fd);
      ::close(fd);
    });
  for (auto& t : drippers) t.join();
  for (int k = 0; k < 2; ++k) {
    SCOPED_TRACE(k == 0 ? "dripping headers" : "dripping a body");
    EXPECT_LT(lines_sent[k].load(), kLines) << "the server waited as long as the client dripped";
    EXPECT_EQ(status_of(answers[k]), 408) << answers[k].substr(0, 300);
  }
  EXPECT_EQ(status_of(get(s.http->port(), "/api/model")), 200);
}

// Issue 24, item 13: connections that send nothing hold no worker thread (main: each held one for
// the 1 s keep-alive wait, so 100 of them kept a normal GET waiting 50 s on 2 threads), and at most
// max_idle_connections are kept: the oldest are closed first.
TEST(ServerHttp, IdleConnectionsHoldUpNobody) {
  RunningServer s([](gmi::server::HttpSettings& st) {
    st.read_timeout_s = 30;  // no idle connection expires during the test
    st.max_idle_connections = 8;
  });
  constexpr int kIdle = 100;
  std::vector<int> idle;
  for (int k = 0; k < kIdle; ++k) {
    const int fd = connect_to(s.http->port());
    ASSERT_GE(fd, 0) << k;
    idle.push_back(fd);
  }
  const std::string r = get(s.http->port(), "/api/model");
  EXPECT_EQ(status_of(r), 200) << r.substr(0, 200);
  // The GET's connection may have waited among the idle ones too, pushing out one more.
  for (int k = 0; k < kIdle - 8 - 1; ++k) EXPECT_TRUE(closed_by_server(idle[k], 5000)) << k;
  for (int k = kIdle - 8; k < kIdle; ++k) EXPECT_FALSE(closed_by_server(idle[k], 0)) << k;
  for (int fd : idle) ::close(fd);
}

// Issue 24, item 14: a request whose body length is ambiguous or malformed is refused at once with
// 400 (and the connection closed, since the rest of it cannot be framed); a length over the limit
// with 413 before any of it arrives (main read until its read timeout); a transfer coding other
// than chunked with 501.
TEST(ServerHttp, AmbiguousOrMalformedFramingIsRefusedAtOnce) {
  RunningServer s(30);  // main waited for the read timeout: this one would outlast the client's 10 s
  const std::string body = "{\"control\": [100, 100]}";
  const std::string cl = "Content-Length: " + std::to_string(body.size()) + "\r\n";
  const std::string post = "POST /api/weights HTTP/1.1\r\nHost: x\r\n";
  std::ostringstream size;
  size << std::hex << body.size();
  const std::string chunked_body = size.str() + "\r\n" + body + "\r\n0\r\n\r\n";
  struct Case {
    std::string request;
    int status;
    std::string field;
  };
  const std::vector<Case> cases = {
      {post + cl + cl + "\r\n" + body, 400, "Content-Length"},
      {post + cl + "content-length: 3\r\n\r\n" + body, 400, "Content-Length"},
      {post + "Transfer-Encoding: chunked\r\n" + cl + "\r\n" + chunked_body, 400,
       "Transfer-Encoding"},
      {post + cl + "Transfer-Encoding: chunked\r\n\r\n" + chunked_body, 400, "Transfer-Encoding"},
      {post + "Transfer-Encoding: chunked\r\nTransfer-Encoding: chunked\r\n\r\n" + chunked_body,
       400, "Transfer-Encoding"},
      {post + "Transfer-Encoding: gzip, chunked\r\n\r\n" + chunked_body, 501,
       "Transfer-Encoding"},
      {post + "Content-Length: -1\r\n\r\n" + body, 400, "Content-Length"},
      {post + "Content-Length: 1e12\r\n\r\n" + body, 400, "Content-Length"},
      {post + "Content-Length: 23x\r\n\r\n" + body, 400, "Content-Length"},
      {post + "Content-Length: +23\r\n\r\n" + body, 400, "Content-Length"},
      {post + "Content-Length: \r\n\r\n" + body, 400, "Content-Length"},
      {post + "Content-Length: 99999999999999999999999\r\n\r\n", 400, "Content-Length"},
      // httplib drops an empty value, percent-decodes values and skips a line without a colon or
      // ending in a bare LF: the framing headers are read from the raw bytes instead.
      {post + "Content-Length: %32%33\r\n\r\n" + body, 400, "Content-Length"},
      {post + "Transfer-Encoding: %63hunked\r\n\r\n" + chunked_body, 501, "Transfer-Encoding"},
      {post + "Transfer-Encoding: \r\n" + cl + "\r\n" + body, 400, "Transfer-Encoding"},
      {post + "Content-Length 23\r\n\r\n" + body, 400, "request"},
      {post + "Content-Length : 23\r\n\r\n" + body, 400, "request"},
      {post + "Content-Length: 23\n\r\n" + body, 400, "request"},
      {post + cl + " folded\r\n\r\n" + body, 400, "request"},
      {post + "Content-Length: 1000000000000\r\n\r\n", 413, "body"},
      {post + "Content-Length: " + std::to_string(gmi::server::limits::kMaxBodyBytes + 1) +
           "\r\n\r\n",
       413, "body"},
      {"GET /api/model HTTP/1.1\r\nHost: x\r\n" + cl + "\r\n" + body, 400, "body"},
      {"DELETE /api/model HTTP/1.1\r\nHost: x\r\nTransfer-Encoding: chunked\r\n\r\n" +
           chunked_body,
       400, "body"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.request.substr(0, c.request.find("\r\n\r\n")));
    const int fd = connect_to(s.http->port());
    ASSERT_GE(fd, 0);
    send_all(fd, c.request);  // the connection stays open: the answer must not wait for more
    const std::string r = read_response(fd);
    EXPECT_EQ(status_of(r), c.status) << r.substr(0, 300);
    EXPECT_EQ(error_field(r), c.field) << r.substr(0, 300);
    EXPECT_TRUE(has_header(r, "Connection: close")) << r.substr(0, 300);
    EXPECT_TRUE(closed_by_server(fd, 5000));
    ::close(fd);
  }
  // The well-framed forms of the same request are answered, on one kept-alive connection.
  const int fd = connect_to(s.http->port());
  ASSERT_GE(fd, 0);
  for (const std::string& request :
       {post + cl + "\r\n" + body, post + "Transfer-Encoding: chunked\r\n\r\n" + chunked_body,
        post + "Transfer-Encoding: Chunked\r\n\r\n" + chunked_body,
        post + "Content-Encoding: identity\r\n" + cl + "\r\n" + body}) {
    ASSERT_TRUE(send_all(fd, request));
    const std::string r = read_response(fd);
    EXPECT_EQ(status_of(r), 200) << request.substr(0, 200) << "\n" << r.substr(0, 300);
  }
  ::close(fd);
}

// Issue 24, items 11 and 14: requests over the header limit get 431, pipelined requests are each
// answered in order, and a POST without a length has an empty body (RFC 9112 6.3; httplib read
// it until the connection closed).
TEST(ServerHttp, HeaderLimitPipeliningAndAPostWithoutLength) {
  RunningServer s(30);
  std::string headers;  // lines of 4 KB until just over the limit
  for (std::size_t k = 0; k * 4000 <= gmi::server::limits::kMaxHeaderBytes; ++k)
    headers += "X-Big-" + std::to_string(k) + ": " + std::string(4000, 'a') + "\r\n";
  const std::string big =
      raw_exchange(s.http->port(), "GET /api/model HTTP/1.1\r\nHost: x\r\n" + headers + "\r\n");
  EXPECT_EQ(status_of(big), 431) << big.substr(0, 300);
  const int fd = connect_to(s.http->port());
  ASSERT_GE(fd, 0);
  const std::string body = "{\"control\": [100, 100]}";
  ASSERT_TRUE(send_all(fd, "GET /api/model HTTP/1.1\r\nHost: x\r\n\r\n"
                           "POST /api/weights HTTP/1.1\r\nHost: x\r\nContent-Length: " +
                               std::to_string(body.size()) + "\r\n\r\n" + body +
                               "POST /api/weights HTTP/1.1\r\nHost: x\r\n\r\n"
                               "GET /missing.js HTTP/1.1\r\nHost: x\r\n\r\n"));
  std::string pending;
  const std::string a = read_response(fd, pending), b = read_response(fd, pending),
                    c = read_response(fd, pending), d = read_response(fd, pending);
  EXPECT_EQ(status_of(a), 200) << a.substr(0, 200);
  EXPECT_EQ(nlohmann::json::parse(body_of(a))["samples"], 6);
  EXPECT_EQ(status_of(b), 200) << b.substr(0, 200);
  EXPECT_TRUE(nlohmann::json::parse(body_of(b)).contains("rho"));
  EXPECT_EQ(status_of(c), 400) << c.substr(0, 200);  // an empty body is not a JSON object
  EXPECT_EQ(error_field(c), "body");
  EXPECT_EQ(status_of(d), 404) << d.substr(0, 200);
  ::close(fd);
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
