#include "gmi/core/progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace gmi {

TerminalProgress::TerminalProgress(bool quiet) : quiet_(quiet), tty_(isatty(2) != 0) {}

void TerminalProgress::stage(const std::string& name, std::size_t total) {
  name_ = name;
  total_ = total;
  last_percent_ = 101;
  if (quiet_) return;
  if (tty_) {
    std::fprintf(stderr, "\r\033[K%s ...", name_.c_str());
    std::fflush(stderr);
  }
}

void TerminalProgress::step(std::size_t done) {
  if (quiet_ || !tty_) return;
  if (total_ == 0) {
    std::fprintf(stderr, "\r\033[K%s ... %zu", name_.c_str(), done);
  } else {
    std::size_t percent = done * 100 / total_;
    if (percent == last_percent_) return;
    last_percent_ = percent;
    std::fprintf(stderr, "\r\033[K%s ... %zu/%zu (%zu%%)", name_.c_str(), done, total_, percent);
  }
  std::fflush(stderr);
}

void TerminalProgress::finish(const std::string& summary) {
  if (quiet_) return;
  if (tty_) std::fprintf(stderr, "\r\033[K");
  if (summary.empty())
    std::fprintf(stderr, "%s: done\n", name_.c_str());
  else
    std::fprintf(stderr, "%s: %s\n", name_.c_str(), summary.c_str());
  std::fflush(stderr);
}

void TerminalProgress::warn(const std::string& message) {
  if (quiet_) return;
  if (tty_) std::fprintf(stderr, "\r\033[K");
  std::fprintf(stderr, "warning: %s\n", message.c_str());
  std::fflush(stderr);
}

}  // namespace gmi
