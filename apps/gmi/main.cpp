// gmi: geostatistical motion interpolation, command line.
// Exit codes: 0 success, 1 bad input or failed work (one line on stderr), 2 usage error.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <string>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "gmi/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{
      "gmi - geostatistical motion interpolation.\n"
      "Blend example motion clips (BVH) placed in a control space by universal kriging, with a\n"
      "reliability estimate for every synthesized motion.\n\n"
      "Start with:  gmi demo        (generates an example family, builds, evaluates)\n"
      "Help on one command:  gmi <command> --help"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gmi 0.1.0");
  gmi::cli::register_info_convert(app);
  gmi::cli::register_generate(app);
  gmi::cli::register_geostat(app);
  gmi::cli::register_model(app);
  gmi::cli::register_demo(app);
  gmi::cli::register_align(app);
  gmi::cli::register_reliability(app);
  gmi::cli::register_serve(app);
  gmi::cli::register_chain(app);
  gmi::cli::register_steer(app);
  // An unknown first word is named, with the list of commands (CLI11 would only say that a
  // subcommand is required).
  if (argc > 1 && argv[1][0] != '-') {
    const std::string word = argv[1];
    std::string names;
    bool known = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; })) {
      known = known || sub->check_name(word);
      names += (names.empty() ? "" : ", ") + sub->get_name();
    }
    if (!known) {
      std::fprintf(stderr, "gmi: unknown command '%s'; the commands are: %s (see 'gmi --help')\n",
                   gmi::printable(word).c_str(), names.c_str());
      return 2;
    }
  }
  return gmi::cli::parse_and_run(app, [&] { app.parse(argc, argv); }, "gmi --help");
}
