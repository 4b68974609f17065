#include "gmi/core/io.hpp"

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "gmi/core/error.hpp"

namespace gmi {
namespace fs = std::filesystem;

std::string read_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), std::string("cannot open for reading: ") + std::strerror(errno));
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(path.string(), "read error");
  return std::move(ss).str();
}

namespace {
fs::path temporary_beside(const fs::path& path) {
  std::random_device rd;
  std::string suffix = ".tmp." + std::to_string(rd() % 1000000);
  fs::path tmp = path;
  tmp += suffix;
  return tmp;
}
}  // namespace

void write_file_atomic(const fs::path& path, const std::function<void(std::ostream&)>& writer,
                       bool binary) {
  std::error_code ec;
  if (path.has_parent_path()) {
    fs::create_directories(path.parent_path(), ec);
    if (ec) fail(path.parent_path().string(), "cannot create folder: " + ec.message());
  }
  const fs::path tmp = temporary_beside(path);
  {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) fail(path.string(), std::string("cannot open for writing: ") + std::strerror(errno));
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
}

void write_file_atomic(const fs::path& path, std::string_view content) {
  write_file_atomic(
      path, [&](std::ostream& out) { out.write(content.data(), content.size()); }, true);
}

}  // namespace gmi
