#pragma once
// gmi::Error: the one exception type for user-facing failures (bad file, bad setting, singular
// system). Its message says what went wrong, where (file:line, clip, field) and, when there is one,
// a hint. Internal invariants are assertions, not Errors.

#include <stdexcept>
#include <string>
#include <string_view>

namespace gmi {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// Builds "where: what (hint: ...)". Any part may be empty.
std::string format_error(const std::string& where, const std::string& what,
                         const std::string& hint = {});

// Throws Error(format_error(where, what, hint)).
[[noreturn]] void fail(const std::string& where, const std::string& what,
                       const std::string& hint = {});

// Text for a one-line message: control bytes (newline, escape, NUL, DEL) shown as \xNN, every
// other byte as it is.
std::string printable(std::string_view s);

// The shortest text that reads back as exactly `v` (std::to_chars): 1.0000001 stays 1.0000001,
// 1e-7 is "1e-07", 1 is "1"; "inf", "-inf", "nan" for the non-finite. For numbers in messages,
// where "%f" would print 1.000000 or 0.000000 and hide the value.
std::string shortest(double v);

// "file:line" for messages; line <= 0 gives just the file.
std::string at(const std::string& file, long line = 0);

}  // namespace gmi
