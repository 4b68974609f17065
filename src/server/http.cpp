// gmi serve's HTTP layer on cpp-httplib (http.hpp).

#include "gmi/server/http.hpp"

#include <httplib.h>
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <nlohmann/json.hpp>
#include <thread>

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
}

bool is_loopback(const std::string& host) {
  return host == "localhost" || host == "::1" || host.rfind("127.", 0) == 0;
}

struct HttpServer::Impl {
  std::shared_ptr<Service> service;
  httplib::Server server;
  std::atomic<bool> entered{false}, finished{false}, stop_requested{false};
};

namespace {

void answer(Service& service, const httplib::Request& req, httplib::Response& res) {
  Reply r = service.handle(req.method, req.target, req.body);
  res.status = r.status;
  for (auto& [name, value] : r.headers) res.set_header(name, value);
  res.set_content(std::move(r.body), r.content_type);
}

}  // namespace

HttpServer::HttpServer(std::shared_ptr<Service> service, const HttpSettings& settings)
    : impl_(std::make_unique<Impl>()), host_(settings.host) {
  settings.validate();
  impl_->service = std::move(service);
  httplib::Server& s = impl_->server;
  const int threads = settings.threads;
  s.new_task_queue = [threads] { return new httplib::ThreadPool(static_cast<size_t>(threads)); };
  s.set_payload_max_length(limits::kMaxBodyBytes);
  s.set_read_timeout(settings.read_timeout_s, 0);
  s.set_write_timeout(settings.write_timeout_s, 0);
  // cpp-httplib serves a keep-alive connection on one worker thread until it closes: with more
  // clients than threads, a connection is closed after a few requests (its client reconnects at
  // once on loopback) so that queued connections get a thread too, and an idle one is closed after
  // 1 s. Worker threads should still be at least the expected concurrent connections.
  s.set_keep_alive_timeout(1);
  s.set_keep_alive_max_count(100);
  s.set_tcp_nodelay(true);
  Service* svc = impl_->service.get();
  auto handler = [svc](const httplib::Request& req, httplib::Response& res) {
    answer(*svc, req, res);
  };
  // Every method and path goes to the service, which routes and refuses; httplib's own static
  // file serving is not used.
  s.Get(".*", handler);
  s.Post(".*", handler);
  s.Put(".*", handler);
  s.Patch(".*", handler);
  s.Delete(".*", handler);
  s.Options(".*", handler);
  // Errors httplib answers itself (payload too large, bad request line, unknown method) get the
  // same JSON error body as the service's.
  s.set_error_handler([](const httplib::Request&, httplib::Response& res) {
    if (!res.body.empty()) return;
    const Reply r = error_reply(res.status, res.status == 413 ? "body" : "request",
                                res.status == 413
                                    ? "request body too large"
                                    : "request refused (HTTP " + std::to_string(res.status) + ")");
    res.set_content(r.body, r.content_type);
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
  if (!impl_->stop_requested) impl_->server.listen_after_bind();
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
