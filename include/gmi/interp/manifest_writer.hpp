#pragma once
// Writing a manifest: the inverse of parse_manifest() (manifest.hpp) for every key that
// docs/manifest-reference.toml shows, as TOML through toml++. Keys whose value is the reader's
// default are left out, except those that say what the family is: name, up, mode, [control] axes
// (and joint and frame for the end-effector extractor), [alignment] gait, and every [[clip]]'s
// name and file. So parse_manifest(manifest_text(m), m.path) gives m back: the same settings and
// clips (Manifest::text, the provenance copy, and ManifestClip::line are the reader's own).
// Numbers are written in the shortest form that reads back to the same double.

#include <string>
#include <string_view>

#include "gmi/interp/manifest.hpp"

namespace gmi {

// The TOML text of `manifest`. `comment` (may be empty or hold several lines) is written first,
// every line prefixed with "# ", then a blank line. Clip files inside the folder of
// manifest.path (or below it) are written relative to that folder, others absolute; with an empty
// manifest.path they are written as they are. Does not validate (a manifest with too few clips is
// written; the reader refuses it).
std::string manifest_text(const Manifest& manifest, std::string_view comment = {});

// Writes manifest_text(manifest, comment) to manifest.path atomically (nothing half-written on
// failure). Throws gmi::Error when manifest.path is empty or the file cannot be written.
void write_manifest(const Manifest& manifest, std::string_view comment = {});

}  // namespace gmi
