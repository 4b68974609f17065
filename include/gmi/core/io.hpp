#pragma once
// Whole-file reading and atomic writing. A write goes to a temporary file beside the target and is
// renamed over it only when complete, so a failure never leaves a half-written file behind.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>

namespace gmi {

// Reads a whole file. Throws Error naming the path when it cannot be opened or read.
std::string read_file(const std::filesystem::path& path);

// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
// Creates missing parent folders. Throws Error naming the path on failure; the target is untouched.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Same, but the content is produced by `writer` into a stream; if `writer` throws, the temporary
// file is removed and the exception propagates.
void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer, bool binary = false);

}  // namespace gmi
