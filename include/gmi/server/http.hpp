#pragma once
// The HTTP layer of `gmi serve`: cpp-httplib (Debian's libcpp-httplib) parsing requests for
// Service::handle and writing its replies, over connections the server keeps to its limits (a
// deadline per request, a bound on idle connections, the framing checked before any body:
// http.cpp says how). Loopback by default.

#include <memory>
#include <string>

#include "gmi/server/service.hpp"

namespace gmi::server {

struct HttpSettings {
  std::string host = "127.0.0.1";  // address to listen on (default loopback only)
  int port = 8080;                 // TCP port; 0 = any free port (see HttpServer::port)
  int threads = 8;                 // request worker threads, 1..limits::kMaxThreads (default 8)
  // Deadline of one request (s): its request line, headers and body must all arrive within this
  // long of the server starting to read it (a client dripping bytes is cut off with 408 all the
  // same), and a new connection that sends nothing is closed after this long.
  int read_timeout_s = 5;
  int write_timeout_s = 5;         // a client that reads nothing for this long is dropped (s)
  // Connections kept open while they wait for a request (new or kept alive; they hold no worker
  // thread): beyond this many the oldest is closed.
  int max_idle_connections = 256;
  void validate() const;           // names the bad field
};

// True for 127.0.0.0/8, ::1 and "localhost".
bool is_loopback(const std::string& host);

class HttpServer {
 public:
  // Binds the socket (gmi::Error naming host and port when that fails); serves nothing until run().
  HttpServer(std::shared_ptr<Service> service, const HttpSettings& settings);
  ~HttpServer();
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  int port() const { return port_; }  // the bound port (the chosen one for port 0)
  const std::string& host() const { return host_; }
  // "http://127.0.0.1:8080/" (IPv6 hosts in brackets).
  std::string url() const;
  // Serves until stop() (from another thread; a stop() before run() makes run() return at once).
  void run();
  void stop();
  // Serves until SIGINT or SIGTERM (both blocked in the calling thread and every thread it starts;
  // call it before starting other threads), then stops and returns.
  void run_until_interrupted();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::string host_;
  int port_ = 0;
};

}  // namespace gmi::server
