// gmi-serve: the process behind `gmi serve`, which checks its options and execs this executable
// with them (cmd_serve.cpp says why). Takes serve's arguments: gmi-serve MODEL [--port ...].
// Exit codes as gmi's: 0 success, 1 bad input or failed work (one line on stderr), 2 usage error.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "gmi/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"gmi-serve - the server behind 'gmi serve' (see 'gmi serve --help')"};
  app.require_subcommand(1);
  gmi::cli::register_serve(app);
  // "gmi-serve ARGS" is parsed as "gmi serve ARGS".
  std::vector<std::string> args;
  for (int i = argc - 1; i >= 1; --i) args.emplace_back(argv[i]);
  args.emplace_back("serve");
  return gmi::cli::parse_and_run(app, [&] { app.parse(args); }, "gmi serve --help");
}
