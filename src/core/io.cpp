#include "gmi/core/io.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>

#include "gmi/core/error.hpp"

namespace gmi {
namespace fs = std::filesystem;

namespace {

std::string size_text(std::uintmax_t bytes) {
  if (bytes >= (std::uintmax_t{1} << 20) && bytes % (std::uintmax_t{1} << 20) == 0)
    return std::to_string(bytes >> 20) + " MiB";
  return std::to_string(bytes) + " bytes";
}

// read_file's checks: a regular file of at most max_bytes. Returns its size, or nullopt when the
// size cannot be told (the reader then stops at max_bytes).
std::optional<std::uintmax_t> checked_input_size(const fs::path& path, std::uintmax_t max_bytes) {
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) {
    const int err = ec ? ec.value() : ENOENT;
    fail(path.string(), std::string("cannot open for reading: ") + std::strerror(err));
  }
  if (fs::is_directory(st)) fail(path.string(), "is a folder, not a file", "name a file in it");
  if (!fs::is_regular_file(st))
    fail(path.string(), "is not a regular file (a device, FIFO or socket)",
         "gmi reads regular files only; copy the data to a file first");
  const std::uintmax_t size = fs::file_size(path, ec);
  if (!ec && size > max_bytes)
    fail(
        path.string(),
        "is " + std::to_string(size) + " bytes, more than gmi reads (" + size_text(max_bytes) + ")",
        "split or shorten the file");
  if (ec) return std::nullopt;
  return size;
}

// read_file after its checks: `known` the size they found (nullopt: not known).
std::string read_checked(const fs::path& path, std::optional<std::uintmax_t> known,
                         std::uintmax_t max_bytes) {
  const bool have_size = known.has_value();
  const std::uintmax_t size = known.value_or(0);
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), std::string("cannot open for reading: ") + std::strerror(errno));
  // The size the file had, read straight into the string (a read that large bypasses the stream's
  // buffer: no copy through a chunk); then in chunks whatever follows, stopping past max_bytes, so
  // a file that grows while being read is still bounded, and one that shrank is cut where it ends.
  std::string text;
  std::size_t have = 0;
  if (have_size && size > 0) {
    text.resize(static_cast<std::size_t>(size));
    in.read(text.data(), static_cast<std::streamsize>(size));
    have = static_cast<std::size_t>(in.gcount());
    text.resize(have);
  }
  if (have == static_cast<std::size_t>(size) || !have_size) {
    std::array<char, 4096> chunk;
    while (in) {
      in.read(chunk.data(), static_cast<std::streamsize>(chunk.size()));
      text.append(chunk.data(), static_cast<std::size_t>(in.gcount()));
      if (text.size() > max_bytes)
        fail(path.string(), "holds more than gmi reads (" + size_text(max_bytes) + ")",
             "split or shorten the file");
    }
  }
  if (in.bad()) fail(path.string(), "read error");
  return text;
}

}  // namespace

std::string read_file(const fs::path& path, std::uintmax_t max_bytes) {
  return read_checked(path, checked_input_size(path, max_bytes), max_bytes);
}

FileBytes::FileBytes(std::string text) : text_(std::move(text)), view_(text_) {}

FileBytes::FileBytes(const fs::path& path, std::uintmax_t max_bytes) {
  constexpr std::uintmax_t kMapFrom = 64 * 1024;
  const std::optional<std::uintmax_t> size = checked_input_size(path, max_bytes);
  if (size && *size >= kMapFrom) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    struct stat st {};
    // The size of the file opened (not of the path's earlier stat), within the limit.
    if (fd >= 0 && ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0 &&
        static_cast<std::uintmax_t>(st.st_size) <= max_bytes) {
      const auto n = static_cast<std::size_t>(st.st_size);
      void* m = ::mmap(nullptr, n, PROT_READ, MAP_PRIVATE, fd, 0);
      if (m != MAP_FAILED) {
        map_ = m;
        map_size_ = n;
        view_ = std::string_view(static_cast<const char*>(m), n);
      }
    }
    if (fd >= 0) ::close(fd);
    if (map_) return;
  }
  text_ = read_checked(path, size, max_bytes);  // small, or not mappable
  view_ = text_;
}

FileBytes::~FileBytes() {
  if (map_) ::munmap(map_, map_size_);
}

namespace {

// Paths to delete if SIGINT or SIGTERM arrives during a write: the temporary file, then the
// folders the write created (deepest first). Fixed buffers, so the handler only calls
// async-signal-safe functions (unlink, rmdir, sigaction, raise).
constexpr std::size_t kSlots = 8;       // concurrent writes covered
constexpr std::size_t kSlotPaths = 16;  // temporary file + created folders per write
constexpr std::size_t kPathMax = 4096;
struct CleanupSlot {
  std::atomic<bool> used{false};
  std::atomic<bool> armed{false};
  int count = 0;  // entries in paths; [0] is the temporary file
  char paths[kSlotPaths][kPathMax];
};
CleanupSlot g_slots[kSlots];
struct sigaction g_previous_int, g_previous_term;
std::once_flag g_install;

void cleanup_all() {
  for (auto& s : g_slots) {
    if (!s.armed.load()) continue;
    if (s.count > 0) ::unlink(s.paths[0]);
    for (int k = 1; k < s.count; ++k) ::rmdir(s.paths[k]);
  }
}

extern "C" void on_fatal_signal(int sig) {
  cleanup_all();
  sigaction(sig, sig == SIGINT ? &g_previous_int : &g_previous_term, nullptr);
  raise(sig);
}

void install_handlers() {
  std::call_once(g_install, [] {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_fatal_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    // Keep a caller's choice to ignore a signal (nohup, shells' background jobs).
    sigaction(SIGINT, nullptr, &g_previous_int);
    sigaction(SIGTERM, nullptr, &g_previous_term);
    if (g_previous_int.sa_handler != SIG_IGN) sigaction(SIGINT, &sa, nullptr);
    if (g_previous_term.sa_handler != SIG_IGN) sigaction(SIGTERM, &sa, nullptr);
  });
}

// Registers a write's temporary file and created folders for removal on SIGINT/SIGTERM while it
// lives. Paths longer than the buffers, or more writes at once than slots, are not covered.
class SignalCleanup {
 public:
  SignalCleanup(const fs::path& tmp, const std::vector<fs::path>& created) {
    install_handlers();
    for (auto& s : g_slots) {
      bool expected = false;
      if (s.used.compare_exchange_strong(expected, true)) {
        slot_ = &s;
        break;
      }
    }
    if (!slot_) return;
    slot_->count = 0;
    add(tmp);
    for (auto it = created.rbegin(); it != created.rend(); ++it) add(*it);
    slot_->armed.store(true);
  }
  ~SignalCleanup() {
    if (!slot_) return;
    slot_->armed.store(false);
    slot_->used.store(false);
  }
  SignalCleanup(const SignalCleanup&) = delete;
  SignalCleanup& operator=(const SignalCleanup&) = delete;

 private:
  void add(const fs::path& p) {
    const std::string s = p.string();
    if (s.size() >= kPathMax || slot_->count >= static_cast<int>(kSlotPaths)) return;
    std::memcpy(slot_->paths[slot_->count], s.c_str(), s.size() + 1);
    ++slot_->count;
  }
  CleanupSlot* slot_ = nullptr;
};

fs::path temporary_beside(const fs::path& path) {
  std::random_device rd;
  std::string suffix = ".tmp." + std::to_string(rd() % 1000000);
  fs::path tmp = path;
  tmp += suffix;
  return tmp;
}

// Creates the missing folders above `path`; returns the ones it created, outermost first.
std::vector<fs::path> create_parents(const fs::path& path) {
  std::vector<fs::path> missing;
  std::error_code ec;
  for (fs::path p = path.parent_path(); !p.empty() && !fs::exists(p, ec); p = p.parent_path()) {
    missing.push_back(p);
    if (p == p.parent_path()) break;
  }
  std::vector<fs::path> created;
  for (auto it = missing.rbegin(); it != missing.rend(); ++it) {
    if (!fs::create_directory(*it, ec) && ec) {
      for (auto c = created.rbegin(); c != created.rend(); ++c) fs::remove(*c, ec);
      fail(it->string(), "cannot create folder: " + ec.message());
    }
    created.push_back(*it);
  }
  return created;
}

void remove_created(const std::vector<fs::path>& created) {
  std::error_code ec;
  for (auto it = created.rbegin(); it != created.rend(); ++it) fs::remove(*it, ec);  // empty only
}

// Writes straight into an existing non-regular file (device, FIFO): there is nothing to replace
// atomically, and renaming over it would destroy it.
void write_in_place(const fs::path& path, const std::function<void(std::ostream&)>& writer,
                    bool binary) {
  std::ofstream out(path, binary ? std::ios::binary | std::ios::out : std::ios::out);
  if (!out) fail(path.string(), std::string("cannot open for writing: ") + std::strerror(errno));
  writer(out);
  out.flush();
  if (!out) fail(path.string(), "write error (device full?)");
}

}  // namespace

void write_file_atomic(const fs::path& requested, const std::function<void(std::ostream&)>& writer,
                       bool binary) {
  std::error_code ec;
  const fs::file_status st = fs::status(requested, ec);
  if (fs::is_directory(st)) fail(requested.string(), "is a folder", "name a file to write");
  if (fs::exists(st) && !fs::is_regular_file(st)) return write_in_place(requested, writer, binary);
  // A link to a regular file: replace the file it points to, and keep the link.
  const fs::path path = fs::is_symlink(fs::symlink_status(requested, ec))
                            ? fs::weakly_canonical(requested, ec)
                            : requested;
  const std::vector<fs::path> created = create_parents(path);
  const fs::path tmp = temporary_beside(path);
  SignalCleanup on_signal(tmp, created);
  try {
    {
      std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
      if (!out)
        fail(path.string(), std::string("cannot open for writing: ") + std::strerror(errno));
      try {
        writer(out);
        out.flush();
        if (!out) fail(path.string(), "write error (disk full?)");
      } catch (...) {
        out.close();
        fs::remove(tmp, ec);
        throw;
      }
    }
    fs::rename(tmp, path, ec);
    if (ec) {
      std::error_code ignored;
      fs::remove(tmp, ignored);
      fail(path.string(), "cannot move the finished file into place: " + ec.message());
    }
  } catch (...) {
    remove_created(created);
    throw;
  }
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  write_file_atomic(
      path, [&](std::ostream& out) { out.write(content.data(), content.size()); }, true);
}

void check_output_is_not_input(const fs::path& output, const std::vector<fs::path>& inputs,
                               const std::string& option) {
  std::error_code ec;
  if (!fs::exists(output, ec)) return;
  for (const fs::path& in : inputs) {
    if (fs::equivalent(output, in, ec) && !ec)
      fail(output.string(), option + " names an input of this command; writing would replace it",
           "choose another output file");
  }
}

}  // namespace gmi
