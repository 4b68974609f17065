#pragma once
// Whole-file reading and atomic writing.
//
// Reading accepts regular files only (not folders, devices, FIFOs or sockets: /dev/zero would never
// end) of at most kMaxInputBytes, so no input can make a reader allocate without bound.
//
// A write goes to a temporary file beside the target and is renamed over it only when complete, so
// a failure never leaves a half-written file behind. The temporary file is also removed when the
// process gets SIGINT or SIGTERM during the write, and folders the write created are removed again
// when it fails. A target that exists and is not a regular file (a device such as /dev/null or
// /dev/full, a FIFO) is written directly, never replaced; a folder is refused.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace gmi {

// Largest file any gmi reader accepts, bytes (256 MiB: about 60 times the longest clip of the CMU
// and Bandai data sets).
inline constexpr std::uintmax_t kMaxInputBytes = std::uintmax_t{256} << 20;

// Reads a whole regular file of at most `max_bytes`. Throws Error naming the path when it cannot be
// opened or read, is not a regular file, or is larger.
std::string read_file(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxInputBytes);

// A whole regular file's bytes, read-only, with read_file's checks, limit and messages. A file of
// 64 KiB or more is mapped (mmap): no copy and no fresh memory, the page cache's own pages (a 400
// KB query file: about 40 us against 350 us read into new memory on the development machine,
// where a first touch of a page costs some 3.5 us); a smaller one, or one that cannot be
// mapped, is read (read_file). The bytes are the file's when opened; as with any mapping, a file
// truncated by another process while it is in use ends this one with SIGBUS.
class FileBytes {
 public:
  explicit FileBytes(const std::filesystem::path& path, std::uintmax_t max_bytes = kMaxInputBytes);
  // Bytes already in memory (kept as they are).
  explicit FileBytes(std::string text);
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  ~FileBytes();
  std::string_view view() const { return view_; }
  bool mapped() const { return map_ != nullptr; }

 private:
  std::string text_;
  void* map_ = nullptr;
  std::size_t map_size_ = 0;
  std::string_view view_;
};

// Writes `content` to `path` atomically (temporary file in the same folder, then rename).
// Creates missing parent folders. Throws Error naming the path on failure; the target is untouched
// and no folder created by this call is left behind.
void write_file_atomic(const std::filesystem::path& path, std::string_view content);

// Same, but the content is produced by `writer` into a stream; if `writer` throws, the temporary
// file is removed and the exception propagates.
void write_file_atomic(const std::filesystem::path& path,
                       const std::function<void(std::ostream&)>& writer, bool binary = false);

// Throws Error when `output` names the same existing file as one of `inputs` (after following
// links), so a command never overwrites what it reads. `option` names the output in the message
// (e.g. "-o").
void check_output_is_not_input(const std::filesystem::path& output,
                               const std::vector<std::filesystem::path>& inputs,
                               const std::string& option = "-o");

}  // namespace gmi
