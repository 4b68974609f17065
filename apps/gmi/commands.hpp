#pragma once
// Each command family registers its subcommands on the root app. A command's callback does the
// parsing of files and options, calls the library, prints; no algorithm lives in apps/.

#include <CLI/CLI.hpp>

namespace gmi::cli {

void register_info_convert(CLI::App& app);  // gmi info, gmi convert        (cmd_bvh.cpp)
void register_generate(CLI::App& app);  // gmi generate reach            (cmd_generate.cpp)
void register_geostat(CLI::App& app);  // gmi geostat variogram|fit|krige|cv  (cmd_geostat.cpp)

void register_model(CLI::App& app);  // gmi build, synth, weights, model  (cmd_model.cpp)

}  // namespace gmi::cli
