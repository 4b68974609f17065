#pragma once
// Each command family registers its subcommands on the root app. A command's callback does the
// parsing of files and options, calls the library, prints; no algorithm lives in apps/.

#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>

#include "gmi/gltf/gltf.hpp"

namespace gmi::cli {

void register_info_convert(CLI::App& app);  // gmi info, gmi convert        (cmd_bvh.cpp)
void register_generate(CLI::App& app);      // gmi generate reach            (cmd_generate.cpp)
void register_geostat(CLI::App& app);       // gmi geostat variogram|fit|krige|cv  (cmd_geostat.cpp)

void register_model(CLI::App& app);  // gmi build, synth, weights, model  (cmd_model.cpp)

void register_demo(CLI::App& app);  // gmi demo                         (cmd_demo.cpp)

void register_align(CLI::App& app);  // gmi align, contacts, segment     (cmd_align.cpp)

// gmi map, variogram, eval, reduce, suggest (cmd_reliability.cpp)
void register_reliability(CLI::App& app);
void register_serve(CLI::App& app);  // gmi serve                        (cmd_serve.cpp)
void register_chain(CLI::App& app);  // gmi chain                        (cmd_chain.cpp)
void register_steer(CLI::App& app);  // gmi steer                        (cmd_steer.cpp)

// "210,40" -> (210, 40); throws gmi::Error naming `what` for anything else.
Eigen::VectorXd parse_vector(const std::string& text, const std::string& what);

// The variogram exponent option, one vocabulary on every command (gmi build, demo, geostat):
// auto | sph | a stable exponent in (0, 2] (geostat::ShapeChoice::parse, which the manifest key
// `p` uses too). A bad value is a usage error (exit 2).
inline constexpr const char* kShapeChoiceHelp =
    "variogram exponent: auto (leave-one-out among sph, 0.5, 1, 1.5, 2), sph (spherical), or a "
    "stable exponent in (0, 2] such as 0.5, 1, 1.5, 2";
CLI::Validator shape_choice_check();

// --scale F of every command that writes BVH (synth, chain, convert): multiplies every length
// written (OFFSETs, end sites, position channels; never rotations). Finite and > 0, else a
// usage error.
CLI::Option* add_scale_option(CLI::App* cmd, double& scale);

// The --scale of a command writing a model's motion: as given, or for a .glb / .gltf output
// without --scale, the metres per unit of the manifest's `length_unit` (0.01 for "cm"; 1 when it
// says none), so that the glTF is in metres (docs/gltf.md).
double output_scale(const std::string& manifest_text, const std::string& manifest_path,
                    const std::string& output, bool scale_given, double scale);

// The embedded manifest's `length_unit` ("" when it says none), or nullopt when the manifest no
// longer parses.
std::optional<std::string> embedded_length_unit(const std::string& manifest_text,
                                                const std::string& manifest_path);

// For a .glb / .gltf output: the character of the model's glTF samples (their first skinned
// clip, read again through the embedded manifest), else null (docs/gltf.md).
std::shared_ptr<const gltf::Character> output_character(const std::string& manifest_text,
                                                        const std::string& manifest_path,
                                                        const std::string& output);

// --seed: a whole number 0 to 2^64 - 1 in decimal digits. CLI11 alone turns -1, 2^64 and 1e23
// into 2^64 - 1; this refuses them (usage error).
CLI::Validator seed_check();

}  // namespace gmi::cli
