#pragma once
// Each command family registers its subcommands on the root app. A command's callback does the
// parsing of files and options, calls the library, prints; no algorithm lives in apps/.

#include <CLI/CLI.hpp>

namespace gmi::cli {

void register_info_convert(CLI::App& app);  // gmi info, gmi convert        (cmd_bvh.cpp)

}  // namespace gmi::cli
