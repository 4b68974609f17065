#pragma once
// The exit-code contract of gmi and gmi-serve in one place: parse (CLI11 parses and runs the
// command's callback), then 0 success; help and version printed by CLI11 (its code); 2 a usage
// error, one line ending with `help_hint`; 1 bad input or failed work (gmi::Error and every other
// exception, out of memory said plainly), one line on stderr.

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <new>

#include "gmi/core/error.hpp"

namespace gmi::cli {

template <class Parse>
int parse_and_run(CLI::App& app, Parse&& parse, const char* help_hint) {
  try {
    parse();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "gmi: %s (see '%s')\n", e.what(), help_hint);
    return 2;
  } catch (const std::bad_alloc&) {
    // Sizes a user's numbers drive are checked before allocating; this is the machine's limit.
    std::fprintf(stderr, "gmi: error: out of memory (the input needs more memory than is free)\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gmi: error: %s\n", gmi::printable(e.what()).c_str());
    return 1;
  }
  return 0;
}

}  // namespace gmi::cli
