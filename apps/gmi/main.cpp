// gmi: geostatistical motion interpolation, command line.
// Exit codes: 0 success, 1 bad input or failed work (one line on stderr), 2 usage error.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <initializer_list>
#include <string>
#include <string_view>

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
  // The command families and the commands each registers (commands.hpp). Building every
  // family's options costs about a twentieth of a short command's time (`gmi geostat krige` on
  // 10,000 queries): when the first word names a command, only its family is registered; if the
  // family turns out not to hold it (a command added without this table), the others follow.
  // Anything else (options, help, an unknown word) registers every family.
  struct Family {
    std::initializer_list<std::string_view> commands;
    void (*add)(CLI::App&);
  };
  const Family families[] = {
      {{"info", "convert"}, gmi::cli::register_info_convert},
      {{"generate"}, gmi::cli::register_generate},
      {{"geostat"}, gmi::cli::register_geostat},
      {{"build", "synth", "weights", "model"}, gmi::cli::register_model},
      {{"demo"}, gmi::cli::register_demo},
      {{"align", "contacts", "segment"}, gmi::cli::register_align},
      {{"map", "variogram", "eval", "reduce", "suggest"}, gmi::cli::register_reliability},
      {{"serve"}, gmi::cli::register_serve},
      {{"chain"}, gmi::cli::register_chain},
      {{"steer"}, gmi::cli::register_steer},
  };
  const Family* only = nullptr;
  if (argc > 1)
    for (const Family& f : families)
      for (const std::string_view c : f.commands)
        if (c == argv[1]) only = &f;
  if (only) {
    only->add(app);
    bool held = false;
    for (const CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
      held = held || sub->check_name(argv[1]);
    for (const Family& f : families)
      if (!held && &f != only) f.add(app);
  } else {
    for (const Family& f : families) f.add(app);
  }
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
