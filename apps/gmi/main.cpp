// gmi: geostatistical motion interpolation, command line.
// Exit codes: 0 success, 1 bad input or failed work (one line on stderr), 2 usage error.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // Usage errors: one line, exit code 2.
    std::fprintf(stderr, "gmi: %s (see 'gmi --help')\n", e.what());
    return 2;
  } catch (const gmi::Error& e) {
    std::fprintf(stderr, "gmi: error: %s\n", e.what());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gmi: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
