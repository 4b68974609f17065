// gmi serve: the model behind a JSON API and the interactive page (docs/serve.md). Parsing and
// printing only; the handlers are gmi::server::Service, the HTTP layer gmi::server::HttpServer.
//
// Compiled twice. In gmi (GMI_SERVE_IN_PROCESS undefined) the command checks its options and then
// execs gmi-serve, the executable next to gmi, with them: so gmi itself does not link the HTTP
// library (cpp-httplib, OpenSSL, brotli), whose loading and initialisation cost every other command
// about 2 ms of process start. In gmi-serve (serve_main.cpp, GMI_SERVE_IN_PROCESS defined) the same
// options run the server.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>
#ifndef GMI_SERVE_IN_PROCESS
#include <unistd.h>

#include <cerrno>
#include <cstring>
#endif

#include "commands.hpp"
#include "gmi/core/error.hpp"
#include "gmi/server/http.hpp"
#include "gmi/server/limits.hpp"

#ifndef GMI_WEB_DIR
#define GMI_WEB_DIR ""
#endif

namespace gmi::cli {

#ifndef GMI_SERVE_IN_PROCESS
namespace serve_detail {

// gmi-serve in the directory of the running executable.
std::filesystem::path serve_executable() {
  std::error_code ec;
  const auto self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) fail("serve", "cannot find the running executable (/proc/self/exe): " + ec.message());
  return self.parent_path() / "gmi-serve";
}

[[noreturn]] void exec_serve(const std::vector<std::string>& args) {
  const auto exe = serve_executable();
  std::vector<char*> argv;
  std::string name = exe.string();
  argv.push_back(name.data());
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::fflush(stdout);
  std::fflush(stderr);
  ::execv(name.c_str(), argv.data());
  fail("serve", "cannot run " + name + ": " + std::strerror(errno),
       "build the gmi-serve target (it sits next to gmi)");
}

}  // namespace serve_detail
#endif

void register_serve(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "serve",
      "Serve a model to the interactive page: a skeleton on a floor that follows sliders and a 2D\n"
      "pad over the reliability map, with the kernel weights, rho and a BVH download; and the "
      "JSON\n"
      "API behind it (docs/serve.md). Listens on loopback unless --host says otherwise. Prints "
      "the\n"
      "URL to open; Ctrl-C stops.\n\n"
      "Examples:\n  gmi generate reach -o fam && gmi build fam/reach.toml -o reach.gmi && gmi "
      "serve "
      "reach.gmi\n  gmi serve reach.gmi --port 0        (any free port)\n"
      "  make serve                         (the demo's model, built once)");
  auto model_path = std::make_shared<std::string>();
  auto settings = std::make_shared<server::HttpSettings>();
  auto page = std::make_shared<std::string>(GMI_WEB_DIR);
  auto api_only = std::make_shared<bool>(false);
  cmd->add_option("MODEL", *model_path, "model file from 'gmi build'")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--port", settings->port, "TCP port (0: any free port)")
      ->capture_default_str()
      ->check(CLI::Range(0, 65535));
  cmd->add_option("--host", settings->host,
                  "address to listen on; anything but loopback lets other machines in")
      ->capture_default_str();
  cmd->add_option("--threads", settings->threads, "request worker threads")
      ->capture_default_str()
      ->check(CLI::Range(1, server::limits::kMaxThreads));
  cmd->add_option("--static", *page, "folder of the page's files (default: the build's page)")
      ->capture_default_str();
  cmd->add_flag("--api-only", *api_only, "serve the JSON API without the page");
  cmd->callback([=] {
#ifndef GMI_SERVE_IN_PROCESS
    std::vector<std::string> args = {*model_path,          "--port",   std::to_string(settings->port),
                                     "--host",             settings->host, "--threads",
                                     std::to_string(settings->threads), "--static", *page};
    if (*api_only) args.push_back("--api-only");
    serve_detail::exec_serve(args);
#else
    auto model = Model::load(*model_path);
    std::optional<std::filesystem::path> root;
    if (!*api_only) {
      if (page->empty() ||
          !std::filesystem::is_regular_file(std::filesystem::path(*page) / "index.html"))
        fail(
            "--static", "'" + *page + "' has no index.html",
            "build the page (cmake builds it into <build>/page), pass --static DIR, or --api-only");
      root = *page;
    }
    auto service = std::make_shared<server::Service>(model, root);
    if (!server::is_loopback(settings->host))
      std::fprintf(stderr,
                   "warning: listening on %s, not loopback: anyone who can reach this machine can "
                   "use the server (no authentication)\n",
                   settings->host.c_str());
    server::HttpServer http(service, *settings);
    std::printf("gmi serve: %s  (model '%s': %d samples, %d axes; Ctrl-C stops)\n",
                http.url().c_str(), model->name().c_str(), model->samples(), model->dimension());
    std::fflush(stdout);
    http.run_until_interrupted();
    std::printf("gmi serve: stopped\n");
#endif
  });
}

}  // namespace gmi::cli
