#pragma once
// Progress reporting for long work. Library code reports through a Progress reference; the CLI
// decides where it goes (a terminal line that redraws, plain lines when stderr is not a terminal,
// nothing, not even warnings, with --quiet).

#include <cstddef>
#include <string>

namespace gmi {

class Progress {
 public:
  virtual ~Progress() = default;
  // Starts a named stage with `total` steps (0: unknown).
  virtual void stage(const std::string& name, std::size_t total) = 0;
  // Reports that `done` of the current stage's steps are finished.
  virtual void step(std::size_t done) = 0;
  // Ends the current stage, with an optional one-line summary.
  virtual void finish(const std::string& summary = {}) = 0;
  // A warning the user should see (silent under --quiet, like everything else on stderr).
  virtual void warn(const std::string& message) = 0;
};

// Reports nothing; warnings are kept (count and last) for callers that want them.
class SilentProgress final : public Progress {
 public:
  void stage(const std::string&, std::size_t) override {}
  void step(std::size_t) override {}
  void finish(const std::string& = {}) override {}
  void warn(const std::string& message) override {
    ++warnings;
    last_warning = message;
  }
  std::size_t warnings = 0;
  std::string last_warning;
};

// Writes to stderr: redraws one line per stage on a terminal, prints stage summaries otherwise.
// quiet = true prints nothing, warnings included (errors still reach stderr through the CLI).
class TerminalProgress final : public Progress {
 public:
  explicit TerminalProgress(bool quiet = false);
  void stage(const std::string& name, std::size_t total) override;
  void step(std::size_t done) override;
  void finish(const std::string& summary = {}) override;
  void warn(const std::string& message) override;

 private:
  bool quiet_;
  bool tty_;
  std::string name_;
  std::size_t total_ = 0;
  std::size_t last_percent_ = 101;
};

}  // namespace gmi
