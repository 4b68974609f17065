// gmi serve's HTTP layer on cpp-httplib (http.hpp).
//
// httplib 0.11 parses requests and writes responses; the connections are ours. Its own connection
// handling cannot bound a slow or idle client: its read timeout is per read (a client dripping a
// byte now and then holds a worker thread for ever), a new or kept-alive connection that sends
// nothing holds a worker for the whole keep-alive wait, its listen backlog is 5, and it reads a
// chunked or compressed body without limit. So:
//   - accepting: httplib's listen loop hands each accepted socket to Server::process_and_close_
//     socket (virtual; our override), on the loop's own thread (InlineQueue): a connection whose
//     request has not arrived waits in the waiting room (one poll() thread for all of them, at
//     most max_idle_connections, the oldest closed first), and one with bytes to read goes to a
//     worker thread (at most limits::kMaxQueuedConnections wait for one);
//   - serving: a worker runs httplib's process_request for one request over a ConnectionStream,
//     whose reads stop at the request's deadline (read_timeout_s from the worker taking it up, for
//     the request line, headers and body together) and at its byte budget (the headers' limit,
//     then the body's as its framing says); then the connection goes back to the waiting room (or
//     the queue, when the next request is already there);
//   - before the body: the framing is checked (one Content-Length of digits or Transfer-Encoding:
//     chunked alone, no content coding) and the body read by our content receiver, which stops at
//     the limit. A refused request's connection is closed (its rest cannot be framed).

#include "gmi/server/http.hpp"

#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <signal.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <climits>
#include <cstring>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <strings.h>
#include <thread>
#include <unordered_map>
#include <vector>

#include "gmi/core/error.hpp"
#include "gmi/server/limits.hpp"

namespace gmi::server {

void HttpSettings::validate() const {
  if (host.empty()) fail("host", "empty", "e.g. 127.0.0.1");
  if (port < 0 || port > 65535) fail("port", "must be in [0, 65535]", "0 picks a free port");
  if (threads < 1 || threads > limits::kMaxThreads)
    fail("threads", "must be in [1, " + std::to_string(limits::kMaxThreads) + "]");
  if (read_timeout_s < 1 || read_timeout_s > 600) fail("read_timeout_s", "must be in [1, 600]");
  if (write_timeout_s < 1 || write_timeout_s > 600) fail("write_timeout_s", "must be in [1, 600]");
  if (max_idle_connections < 1 || max_idle_connections > limits::kMaxIdleConnections)
    fail("max_idle_connections",
         "must be in [1, " + std::to_string(limits::kMaxIdleConnections) + "]");
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

// Named, not anonymous: HttpServer::Impl holds these types, and a unity build puts this file in
// one translation unit with service.cpp.
namespace wire {

using Clock = std::chrono::steady_clock;

// A kept-alive connection waits this long for its next request (s), and is closed after this many.
constexpr int kKeepAliveSeconds = 1;
constexpr int kKeepAliveRequests = 100;
// A refused request's connection: after the reply, input is read and dropped for at most this long
// and this many bytes before the close, so that the client reads the reply rather than a reset.
constexpr auto kLingerTime = std::chrono::milliseconds(500);
constexpr std::size_t kLingerBytes = 256 * 1024;

// Waits until `fd` is ready for `events` or `deadline` passes: false on the deadline (a poll error
// counts as ready: the recv or send that follows reports it).
bool wait_for(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd, events, 0};
    const int r = ::poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), INT_MAX)));
    if (r > 0 || (r < 0 && errno != EINTR)) return true;
  }
}

bool readable_now(int fd) {
  pollfd p{fd, POLLIN, 0};
  return ::poll(&p, 1, 0) > 0;
}

// One client connection, owned by whoever holds it: the waiting room, the queue or a worker.
struct Connection {
  int fd = -1;
  // Bytes received and not yet consumed (the start of a pipelined request, too).
  std::array<char, 4096> in{};
  std::size_t in_pos = 0, in_len = 0;
  int requests_left = kKeepAliveRequests;
  // The request being read: its deadline, the bytes it may still take, what stopped it.
  Clock::time_point deadline{};
  std::size_t budget = 0;
  bool in_head = true;  // reading the request line and headers (else the body)
  bool deadline_hit = false, budget_hit = false;
  bool must_close = false;  // refused before its end: the rest of it cannot be framed
  bool replied = false;     // a byte of the reply was sent
  std::string head;         // the request line and headers as received (framing_refusal)
  bool buffered() const { return in_pos < in_len; }
};

// The connection a worker thread is serving (httplib's handlers get the request, not the stream).
thread_local Connection* current = nullptr;

void close_connection(Connection* c, bool linger = false) {
  if (linger) {
    // The reply is sent; the client may still be sending the request's rest. Closing with
    // unread input would reset the connection and could lose the reply in the client's buffer.
    ::shutdown(c->fd, SHUT_WR);
    const auto until = Clock::now() + kLingerTime;
    std::size_t dropped = 0;
    char buf[16384];
    while (dropped < kLingerBytes && wait_for(c->fd, POLLIN, until)) {
      const ssize_t n = ::recv(c->fd, buf, sizeof buf, MSG_DONTWAIT);
      if (n == 0 || (n < 0 && errno != EINTR && errno != EAGAIN)) break;
      if (n > 0) dropped += static_cast<std::size_t>(n);
    }
  }
  ::shutdown(c->fd, SHUT_RDWR);
  ::close(c->fd);
  delete c;
}

std::string ip_of(const sockaddr_storage& a, int& port) {
  char text[INET6_ADDRSTRLEN] = "";
  if (a.ss_family == AF_INET) {
    const auto& v4 = reinterpret_cast<const sockaddr_in&>(a);
    ::inet_ntop(AF_INET, &v4.sin_addr, text, sizeof text);
    port = ntohs(v4.sin_port);
  } else if (a.ss_family == AF_INET6) {
    const auto& v6 = reinterpret_cast<const sockaddr_in6&>(a);
    ::inet_ntop(AF_INET6, &v6.sin6_addr, text, sizeof text);
    port = ntohs(v6.sin6_port);
  }
  return text;
}

// httplib's view of a Connection for one request: reads stop at the request's deadline and
// budget; writes wait at most the write timeout each.
class ConnectionStream final : public httplib::Stream {
 public:
  ConnectionStream(Connection& c, int write_timeout_s) : c_(c), write_timeout_(write_timeout_s) {}

  bool is_readable() const override {
    return c_.buffered() || wait_for(c_.fd, POLLIN, c_.deadline);
  }
  bool is_writable() const override {
    return wait_for(c_.fd, POLLOUT, Clock::now() + write_timeout_);
  }
  ssize_t read(char* ptr, size_t size) override {
    if (size == 0) return 0;
    if (c_.budget == 0) {
      c_.budget_hit = true;
      return -1;
    }
    while (!c_.buffered()) {
      if (!wait_for(c_.fd, POLLIN, c_.deadline)) {
        c_.deadline_hit = true;
        return -1;
      }
      const ssize_t n = ::recv(c_.fd, c_.in.data(), c_.in.size(), MSG_DONTWAIT);
      if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
      if (n <= 0) return n;  // 0: the client closed
      c_.in_pos = 0;
      c_.in_len = static_cast<std::size_t>(n);
    }
    const std::size_t n = std::min({size, c_.in_len - c_.in_pos, c_.budget});
    std::memcpy(ptr, c_.in.data() + c_.in_pos, n);
    if (c_.in_head) c_.head.append(ptr, n);
    c_.in_pos += n;
    c_.budget -= n;
    return static_cast<ssize_t>(n);
  }
  ssize_t write(const char* ptr, size_t size) override {
    if (!wait_for(c_.fd, POLLOUT, Clock::now() + write_timeout_)) return -1;
    ssize_t n;
    do n = ::send(c_.fd, ptr, size, MSG_NOSIGNAL | MSG_DONTWAIT);
    while (n < 0 && errno == EINTR);
    if (n < 0 && errno == EAGAIN) return 0;  // write_data tries again
    if (n > 0) c_.replied = true;
    return n;
  }
  void get_remote_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    port = 0;
    if (::getpeername(c_.fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip = ip_of(a, port);
  }
  void get_local_ip_and_port(std::string& ip, int& port) const override {
    sockaddr_storage a{};
    socklen_t len = sizeof a;
    port = 0;
    if (::getsockname(c_.fd, reinterpret_cast<sockaddr*>(&a), &len) == 0) ip = ip_of(a, port);
  }
  socket_t socket() const override { return c_.fd; }

 private:
  Connection& c_;
  std::chrono::seconds write_timeout_;
};

// httplib's listen loop runs each accepted socket's job at once on its own thread: ours only
// decides where the connection waits (HttpServer::Impl::admit).
struct InlineQueue final : httplib::TaskQueue {
  void enqueue(std::function<void()> fn) override { fn(); }
  void shutdown() override {}
};

// httplib's Server with the accepted sockets handed to `admit` instead of its own loop.
class Server final : public httplib::Server {
 public:
  explicit Server(std::function<void(int)> admit) : admit_(std::move(admit)) {}
  // One request on `strm` (httplib parses it, routes it and writes the reply).
  bool serve_one(httplib::Stream& strm, bool close_connection, bool& client_closes) {
    return process_request(strm, close_connection, client_closes, nullptr);
  }
  // httplib listens with a backlog of 5: connections beyond it while the loop is busy are
  // dropped and retried by the client a second later. listen() again raises it.
  void widen_backlog() { ::listen(svr_sock_, limits::kListenBacklog); }

 private:
  bool process_and_close_socket(socket_t sock) override {
    admit_(sock);
    return true;
  }
  std::function<void(int)> admit_;
};

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && ::strncasecmp(a.data(), b.data(), a.size()) == 0;
}

bool is_digits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
}

// The framing headers as sent. httplib's parsed headers cannot be trusted for these: it drops a
// header with an empty value, percent-decodes values ("Content-Length: %32" is 2) and skips a line
// without a colon or ending in a bare LF, where another reader of the same bytes would not.
struct Framing {
  std::vector<std::string> lengths, codings, encodings;  // Content-, Transfer-, Content-Encoding
  std::optional<Reply> malformed;
};

Framing framing_of(std::string_view head) {
  Framing f;
  std::size_t pos = head.find('\n');  // past the request line
  while (pos != std::string_view::npos && pos + 1 < head.size()) {
    const std::size_t start = pos + 1;
    pos = head.find('\n', start);
    const std::string_view line =
        head.substr(start, (pos == std::string_view::npos ? head.size() : pos) - start);
    if (line == "\r") break;  // the blank line that ends the headers
    auto bad = [&](const std::string& what) {
      f.malformed = error_reply(400, "request",
                                what + ": '" + printable(line.substr(0, 100)) + "'",
                                "send one 'Name: value' line per header, each ending in CRLF");
    };
    if (line.empty() || line.back() != '\r') return bad("a header line not ending in CRLF"), f;
    if (line.front() == ' ' || line.front() == '\t')
      return bad("a folded header line (obsolete)"), f;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) return bad("a header line without a colon"), f;
    const std::string_view name = line.substr(0, colon);
    if (name.find_first_of(" \t") != std::string_view::npos)
      return bad("white space in a header name"), f;
    std::string_view value = line.substr(colon + 1, line.size() - 1 - (colon + 1));
    while (!value.empty() && (value.front() == ' ' || value.front() == '\t')) value.remove_prefix(1);
    while (!value.empty() && (value.back() == ' ' || value.back() == '\t')) value.remove_suffix(1);
    if (iequals(name, "Content-Length")) f.lengths.emplace_back(value);
    if (iequals(name, "Transfer-Encoding")) f.codings.emplace_back(value);
    if (iequals(name, "Content-Encoding")) f.encodings.emplace_back(value);
  }
  return f;
}

// The request's framing (RFC 9112 section 6), checked once its headers are read and before any of
// its body: at most one Content-Length, of digits, within the limit, or Transfer-Encoding: chunked
// alone; no content coding (the API takes plain JSON; httplib would inflate it without bound); no
// body on a method that has none. A refusal, or nothing: then the connection's budget becomes the
// body's.
std::optional<Reply> framing_refusal(const httplib::Request& req, Connection& c) {
  const Framing f = framing_of(c.head);
  if (f.malformed) return f.malformed;
  if (f.lengths.size() > 1)
    return error_reply(400, "Content-Length", "more than one Content-Length header",
                       "send one Content-Length");
  if (f.codings.size() > 1)
    return error_reply(400, "Transfer-Encoding", "more than one Transfer-Encoding header",
                       "send the body with one Content-Length");
  if (!f.lengths.empty() && !f.codings.empty())
    return error_reply(400, "Transfer-Encoding", "both Transfer-Encoding and Content-Length",
                       "send one of them");
  bool chunked = false;
  std::uint64_t length = 0;
  if (!f.codings.empty()) {
    const std::string& te = f.codings[0];
    if (te.empty())
      return error_reply(400, "Transfer-Encoding", "an empty Transfer-Encoding header");
    if (!iequals(te, "chunked"))
      return error_reply(501, "Transfer-Encoding",
                         "transfer coding '" + printable(te.substr(0, 100)) + "' is not supported",
                         "send Content-Length, or Transfer-Encoding: chunked alone");
    chunked = true;
  }
  if (!f.lengths.empty()) {
    const std::string& v = f.lengths[0];
    if (!is_digits(v) || v.size() > 18)
      return error_reply(400, "Content-Length",
                         "'" + printable(v.substr(0, 100)) + "' is not a number of bytes",
                         "send the body's length in decimal digits");
    length = std::stoull(v);
    if (length > limits::kMaxBodyBytes)
      return error_reply(413, "body", "request body of " + v + " bytes is too large",
                         "at most " + std::to_string(limits::kMaxBodyBytes) + " bytes");
  }
  for (const std::string& e : f.encodings)
    if (!iequals(e, "identity"))
      return error_reply(415, "Content-Encoding",
                         "content coding '" + printable(e.substr(0, 100)) + "' is not accepted",
                         "send the JSON uncompressed");
  if (req.get_header_value("Content-Type").rfind("multipart/", 0) == 0)
    return error_reply(415, "Content-Type", "multipart bodies are not accepted",
                       "send application/json");
  // (httplib skips a DELETE's chunked body, which would then be read as the next request.)
  const bool takes_body = req.method == "POST" || req.method == "PUT" || req.method == "PATCH";
  if (!takes_body && (chunked || length > 0))
    return error_reply(400, "body", "a " + printable(req.method) + " request carries no body");
  c.in_head = false;
  c.budget = chunked ? limits::kMaxChunkedBodyBytes : static_cast<std::size_t>(length);
  return std::nullopt;
}

void refuse(Connection& c, httplib::Response& res, const Reply& r) {
  c.must_close = true;
  res.status = r.status;
  res.set_header("Connection", "close");
  res.set_content(r.body, r.content_type);
}

void answer(Service& service, const httplib::Request& req, std::string_view body,
            httplib::Response& res) {
  Reply r = service.handle(req.method, req.target, body);
  res.status = r.status;
  for (auto& [name, value] : r.headers) res.set_header(name, value);
  res.set_content(std::move(r.body), r.content_type);
}

}  // namespace wire

using namespace wire;

struct HttpServer::Impl {
  std::shared_ptr<Service> service;
  HttpSettings settings;
  Server server{[this](int fd) { admit(fd); }};
  std::atomic<bool> entered{false}, finished{false}, stop_requested{false};
  std::atomic<bool> stopping{false};  // in-flight requests finish, nothing new is taken

  // Connections between requests. `mutex` guards everything below.
  struct Parked {
    Connection* c;
    Clock::time_point until;
  };
  std::mutex mutex;
  bool serving = false;  // run() is taking connections
  std::unique_ptr<httplib::ThreadPool> workers;
  int queued = 0;                // connections waiting for a worker
  std::vector<Parked> parked;    // the waiting room, oldest first
  bool room_closing = false;
  int wake_fd = -1;              // eventfd: the waiting room's list changed
  std::thread room;

  // A new connection (httplib's listen thread).
  void admit(int fd) {
    auto* c = new Connection;
    c->fd = fd;
    wait_for_request(c, Clock::now() + std::chrono::seconds(settings.read_timeout_s));
  }

  // To a worker if its next request has begun to arrive, else to the waiting room until `until`.
  void wait_for_request(Connection* c, Clock::time_point until) {
    if (c->buffered() || readable_now(c->fd))
      enqueue(c);
    else
      park(c, until);
  }

  void enqueue(Connection* c) {
    std::unique_lock lock(mutex);
    if (!serving || stopping || queued >= limits::kMaxQueuedConnections) {
      lock.unlock();
      close_connection(c);
      return;
    }
    ++queued;
    workers->enqueue([this, c] {
      {
        std::lock_guard l(mutex);
        --queued;
      }
      serve(c);
    });
  }

  void park(Connection* c, Clock::time_point until) {
    Connection* evicted = nullptr;
    {
      std::lock_guard lock(mutex);
      if (!serving || room_closing || stopping) {
        evicted = c;
      } else {
        parked.push_back({c, until});
        if (parked.size() > static_cast<std::size_t>(settings.max_idle_connections)) {
          evicted = parked.front().c;
          parked.erase(parked.begin());
        }
      }
    }
    wake_room();
    if (evicted) close_connection(evicted);
  }

  void wake_room() const {
    const std::uint64_t one = 1;
    if (wake_fd >= 0 && ::write(wake_fd, &one, sizeof one) < 0) {
      // The counter is full: the room is awake already.
    }
  }

  // The waiting room's thread: one poll() over every parked connection; a readable one (a
  // request, or the client's close) goes to a worker, an expired one is closed.
  void watch() {
    std::vector<pollfd> fds;
    std::vector<Connection*> ready, expired;
    for (;;) {
      int timeout = -1;
      {
        std::lock_guard lock(mutex);
        if (room_closing) return;
        fds.assign(1, pollfd{wake_fd, POLLIN, 0});
        auto nearest = Clock::time_point::max();
        for (const Parked& p : parked) {
          fds.push_back({p.c->fd, POLLIN, 0});
          nearest = std::min(nearest, p.until);
        }
        if (nearest != Clock::time_point::max()) {
          const auto left = std::chrono::ceil<std::chrono::milliseconds>(nearest - Clock::now());
          timeout = static_cast<int>(std::clamp<long long>(left.count(), 0, INT_MAX));
        }
      }
      if (::poll(fds.data(), fds.size(), timeout) < 0 && errno != EINTR) return;
      std::uint64_t wakes;
      if (fds[0].revents && ::read(wake_fd, &wakes, sizeof wakes) < 0) {
        // Nothing to clear.
      }
      std::unordered_map<int, short> events;
      for (std::size_t k = 1; k < fds.size(); ++k)
        if (fds[k].revents) events[fds[k].fd] = fds[k].revents;
      ready.clear();
      expired.clear();
      {
        std::lock_guard lock(mutex);
        const auto now = Clock::now();
        // An fd closed and reused since the poll would show a stale event: a connection is
        // taken as readable only if it is readable now.
        std::erase_if(parked, [&](const Parked& p) {
          if (events.count(p.c->fd) && readable_now(p.c->fd)) {
            ready.push_back(p.c);
            return true;
          }
          if (p.until <= now) {
            expired.push_back(p.c);
            return true;
          }
          return false;
        });
      }
      for (Connection* c : expired) close_connection(c);
      for (Connection* c : ready) enqueue(c);
    }
  }

  // A worker: one request of `c`, then `c` waits for its next one (or is closed).
  void serve(Connection* c) {
    if (stopping) return close_connection(c);
    c->deadline = Clock::now() + std::chrono::seconds(settings.read_timeout_s);
    c->budget = limits::kMaxHeaderBytes;
    c->in_head = true;
    c->deadline_hit = c->budget_hit = c->must_close = c->replied = false;
    c->head.clear();
    ConnectionStream strm(*c, settings.write_timeout_s);
    const bool last = c->requests_left <= 1;
    bool client_closes = false;
    current = c;
    const bool ok = server.serve_one(strm, last, client_closes);
    current = nullptr;
    --c->requests_left;
    if (!ok && c->deadline_hit && !c->replied) {
      // The request line itself did not arrive in time (httplib answers nothing then).
      const Reply r = error_reply(408, "request", "the request did not arrive within " +
                                                      std::to_string(settings.read_timeout_s) +
                                                      " s");
      const std::string text = "HTTP/1.1 408 Request Timeout\r\nConnection: close\r\n"
                               "Content-Type: " + r.content_type + "\r\nContent-Length: " +
                               std::to_string(r.body.size()) + "\r\n\r\n" + r.body;
      ::send(c->fd, text.data(), text.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      return close_connection(c, true);
    }
    if (c->must_close) return close_connection(c, ok);
    if (!ok || client_closes || last || stopping) return close_connection(c);
    wait_for_request(c, Clock::now() + std::chrono::seconds(kKeepAliveSeconds));
  }

  void start() {
    wake_fd = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
    if (wake_fd < 0) fail("serve", std::string("cannot make an eventfd: ") + std::strerror(errno));
    std::lock_guard lock(mutex);
    workers = std::make_unique<httplib::ThreadPool>(static_cast<std::size_t>(settings.threads));
    serving = true;
    room = std::thread([this] { watch(); });
  }

  // After httplib's loop returned (nothing more is admitted): parked and queued connections are
  // closed, requests in flight finish.
  void finish() {
    std::vector<Parked> left;
    {
      std::lock_guard lock(mutex);
      room_closing = true;
    }
    wake_room();
    room.join();
    {
      std::lock_guard lock(mutex);
      serving = false;
      left.swap(parked);
    }
    for (const Parked& p : left) close_connection(p.c);
    workers->shutdown();  // the queued jobs run, see `stopping` and close
    workers.reset();
    ::close(wake_fd);
    wake_fd = -1;
  }
};

HttpServer::HttpServer(std::shared_ptr<Service> service, const HttpSettings& settings)
    : impl_(std::make_unique<Impl>()), host_(settings.host) {
  settings.validate();
  impl_->service = std::move(service);
  impl_->settings = settings;
  httplib::Server& s = impl_->server;
  s.new_task_queue = [] { return new InlineQueue; };
  // Only SO_REUSEADDR (a restarted server binds while the old one's connections are in
  // TIME_WAIT); httplib's default adds SO_REUSEPORT, with which a second server bound the same
  // port and took a share of the connections.
  s.set_socket_options([](socket_t sock) {
    int yes = 1;
    ::setsockopt(sock, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
  });
  // httplib's own limits stay as backstops; ours are enforced by ConnectionStream and the
  // content receiver below. Its keep-alive figures only go into the Keep-Alive header.
  s.set_payload_max_length(limits::kMaxBodyBytes);
  s.set_read_timeout(settings.read_timeout_s, 0);
  s.set_write_timeout(settings.write_timeout_s, 0);
  s.set_keep_alive_timeout(kKeepAliveSeconds);
  s.set_keep_alive_max_count(kKeepAliveRequests);
  s.set_tcp_nodelay(true);
  Service* svc = impl_->service.get();
  // The framing, checked before any body is read (and before "100 Continue" is sent).
  s.set_pre_routing_handler([](const httplib::Request& req, httplib::Response& res) {
    if (auto r = framing_refusal(req, *current)) {
      refuse(*current, res, *r);
      return httplib::Server::HandlerResponse::Handled;
    }
    return httplib::Server::HandlerResponse::Unhandled;
  });
  s.set_expect_100_continue_handler([](const httplib::Request& req, httplib::Response& res) {
    if (auto r = framing_refusal(req, *current)) {
      refuse(*current, res, *r);
      return r->status;
    }
    return 100;
  });
  // Every method and path goes to the service, which routes and refuses; httplib's own static
  // file serving is not used. Bodies are read by the receiver here, which stops at the limit
  // (httplib's payload limit does not cover a chunked body); a request without Content-Length or
  // Transfer-Encoding has none (RFC 9112 6.3; httplib would read until the client closes).
  auto handler = [svc](const httplib::Request& req, httplib::Response& res) {
    answer(*svc, req, {}, res);
  };
  auto with_body = [svc](const httplib::Request& req, httplib::Response& res,
                         const httplib::ContentReader& read) {
    Connection& c = *current;
    std::string body;
    if (req.has_header("Content-Length") || req.has_header("Transfer-Encoding")) {
      bool over = false;
      const bool whole = read([&](const char* data, size_t n) {
        if (n > limits::kMaxBodyBytes - body.size()) {
          over = true;
          return false;
        }
        body.append(data, n);
        return true;
      });
      if (!whole) {
        const std::string limit = std::to_string(limits::kMaxBodyBytes);
        refuse(c, res,
               over || c.budget_hit
                   ? error_reply(413, "body", "request body over " + limit + " bytes",
                                 "at most " + limit + " bytes")
               : c.deadline_hit
                   ? error_reply(408, "body", "the request body did not arrive in time",
                                 "send the whole request within the server's read timeout")
                   : error_reply(400, "body", "the request body is cut short or badly chunked"));
        return;
      }
    }
    answer(*svc, req, body, res);
  };
  s.Get(".*", handler);
  s.Post(".*", with_body);
  s.Put(".*", with_body);
  s.Patch(".*", with_body);
  s.Delete(".*", with_body);
  s.Options(".*", handler);
  // Errors httplib answers itself (a bad request line or headers, a request that did not arrive
  // in time, headers over the limit) get the same JSON error body as the service's, and close
  // the connection: the request was not read to its end.
  const int read_timeout_s = settings.read_timeout_s;
  s.set_error_handler([read_timeout_s](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    Connection* c = current;
    if (c) {
      c->must_close = true;
      if (c->deadline_hit)
        res.status = 408;
      else if (c->budget_hit && c->in_head)
        res.status = 431;
    }
    Reply r;
    if (res.status == 408)
      r = error_reply(408, "request",
                      "the request did not arrive within " + std::to_string(read_timeout_s) + " s",
                      "send the whole request at once");
    else if (res.status == 431)
      r = error_reply(431, "request",
                      "request line and headers over " +
                          std::to_string(limits::kMaxHeaderBytes) + " bytes");
    else if (res.status == 413)
      r = error_reply(413, "body", "request body too large");
    else
      r = error_reply(res.status, "request",
                      "request refused (HTTP " + std::to_string(res.status) + ")");
    res.set_header("Connection", "close");
    res.set_content(r.body, r.content_type);
  });
  // A reply that closes the connection does not also announce keep-alive.
  s.set_post_routing_handler([](const httplib::Request&, httplib::Response& res) {
    if (res.get_header_value("Connection") == "close") res.headers.erase("Keep-Alive");
  });
  s.set_exception_handler([](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
    const Reply r = error_reply(500, "request", "internal error");
    res.status = 500;
    res.set_content(r.body, r.content_type);
  });
  if (settings.port == 0) {
    port_ = s.bind_to_any_port(settings.host);
    if (port_ < 0) fail(settings.host, "cannot listen on any port of this address");
  } else {
    if (!s.bind_to_port(settings.host, settings.port))
      fail(settings.host + ":" + std::to_string(settings.port), "cannot listen there",
           "is the port in use? try --port 0 for a free one");
    port_ = settings.port;
  }
  impl_->server.widen_backlog();
}

HttpServer::~HttpServer() {
  impl_->server.stop();
}

std::string HttpServer::url() const {
  const bool v6 = host_.find(':') != std::string::npos;
  return "http://" + (v6 ? "[" + host_ + "]" : host_) + ":" + std::to_string(port_) + "/";
}

// httplib's stop() does nothing unless its loop is running, so a stop() that comes before run()
// reached the loop would be lost: run() refuses to start after a stop(), and stop() waits for a
// run() that has begun to be running (or to be done). Sequentially consistent atomics: of the two
// threads at least one sees the other's flag.
void HttpServer::run() {
  impl_->entered = true;
  if (!impl_->stop_requested) {
    impl_->start();
    impl_->server.listen_after_bind();
    impl_->stopping = true;
    impl_->finish();
  }
  impl_->finished = true;
}

void HttpServer::stop() {
  impl_->stop_requested = true;
  while (impl_->entered && !impl_->finished && !impl_->server.is_running())
    std::this_thread::yield();
  impl_->server.stop();
}

void HttpServer::run_until_interrupted() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  std::atomic<bool> signalled{false};
  std::thread waiter([this, set, &signalled] {
    int sig = 0;
    sigwait(&set, &sig);
    signalled = true;
    stop();
  });
  run();
  // run() returns after stop(); when it returned for another reason the waiter is woken here.
  if (!signalled) pthread_kill(waiter.native_handle(), SIGTERM);
  waiter.join();
}

}  // namespace gmi::server
