#pragma once
// Doubles to text and back as std::to_chars and std::from_chars do, where the standard library has
// their floating-point overloads; where it has not (libc++ before LLVM 14, such as Emscripten
// 3.1.6's, which compiles the page's WebAssembly runtime: web/wasm), the same from snprintf and
// strtod.

#include <charconv>

namespace gmi {

// The shortest text that reads back as exactly `v`: std::to_chars(first, last, v) ("0.1", "-0",
// "1e+298", "1e-07", "inf", "nan"). Returns the end; [first, last) must hold 32 characters.
char* to_chars_shortest(char* first, char* last, double v);
// std::to_chars(first, last, v, std::chars_format::general, precision): printf's "%.*g".
char* to_chars_general(char* first, char* last, double v, int precision);
// std::from_chars(first, last, v) for a double (general format: no leading '+' or blank, no hex;
// "inf", "nan" read; out of range: result_out_of_range, v unchanged).
std::from_chars_result from_chars(const char* first, const char* last, double& v);

namespace detail {
// The snprintf/strtod forms of the three above (used where std::to_chars and std::from_chars have
// no double overloads; compiled everywhere, so that tests/core checks them against the standard's).
char* shortest_by_printf(char* first, char* last, double v);
char* general_by_printf(char* first, char* last, double v, int precision);
std::from_chars_result from_chars_by_strtod(const char* first, const char* last, double& v);
}  // namespace detail

}  // namespace gmi
