#include "gmi/geostat/csv.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <set>
#include <string_view>

#include "gmi/core/error.hpp"
#include "gmi/core/io.hpp"
#include "gmi/core/limits.hpp"

namespace gmi::geostat {

namespace {

std::vector<std::string> split(std::string_view line) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    std::string_view f =
        line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
    while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
    while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
    if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
    out.emplace_back(f);
    if (comma == std::string_view::npos) break;
    start = comma + 1;
  }
  return out;
}

bool parse_number(const std::string& s, double& out) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  if (errno == ERANGE && std::abs(out) > 1) return false;  // overflow (underflow to 0 is fine)
  return std::isfinite(out);
}

// One data field: trimmed of blanks and of one pair of double quotes, then read by from_chars
// (shortest and exact); anything from_chars does not take as a whole (a leading '+', hex, an
// underflow) goes to parse_number, so both accept the same numbers.
bool parse_field(std::string_view f, double& out) {
  while (!f.empty() && (f.front() == ' ' || f.front() == '\t')) f.remove_prefix(1);
  while (!f.empty() && (f.back() == ' ' || f.back() == '\t')) f.remove_suffix(1);
  if (f.size() >= 2 && f.front() == '"' && f.back() == '"') f = f.substr(1, f.size() - 2);
  const auto [end, ec] = std::from_chars(f.data(), f.data() + f.size(), out);
  if (ec == std::errc() && end == f.data() + f.size()) return std::isfinite(out);
  return parse_number(std::string(f), out);
}

}  // namespace

namespace shortest_detail {

#ifdef __SIZEOF_INT128__
__extension__ typedef unsigned __int128 U128;  // GCC and Clang on 64-bit targets
#endif

// 5^q for q <= 21 (fits in 64 bits: 5^21 < 2^49).
constexpr std::uint64_t kPow5[22] = {1ull,
                                     5ull,
                                     25ull,
                                     125ull,
                                     625ull,
                                     3125ull,
                                     15625ull,
                                     78125ull,
                                     390625ull,
                                     1953125ull,
                                     9765625ull,
                                     48828125ull,
                                     244140625ull,
                                     1220703125ull,
                                     6103515625ull,
                                     30517578125ull,
                                     152587890625ull,
                                     762939453125ull,
                                     3814697265625ull,
                                     19073486328125ull,
                                     95367431640625ull,
                                     476837158203125ull};

// 10^(i - 4) for i <= 19, the doubles nearest.
constexpr double kPow10Double[20] = {1e-4, 1e-3, 1e-2, 1e-1, 1e0,  1e1,  1e2,  1e3,  1e4,  1e5,
                                     1e6,  1e7,  1e8,  1e9,  1e10, 1e11, 1e12, 1e13, 1e14, 1e15};

// 10^i for i <= 19.
constexpr std::uint64_t kPow10[20] = {1ull,
                                      10ull,
                                      100ull,
                                      1000ull,
                                      10000ull,
                                      100000ull,
                                      1000000ull,
                                      10000000ull,
                                      100000000ull,
                                      1000000000ull,
                                      10000000000ull,
                                      100000000000ull,
                                      1000000000000ull,
                                      10000000000000ull,
                                      100000000000000ull,
                                      1000000000000000ull,
                                      10000000000000000ull,
                                      100000000000000000ull,
                                      1000000000000000000ull,
                                      10000000000000000000ull};

constexpr char kDigitPairs[] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

// The fast path of write_shortest; nullptr when v is not in its domain (the caller then uses
// std::to_chars). The method is Ryu's (Adams 2018) with exact 128-bit integers in place of its
// tables: the rounding interval of v, scaled by 10^q to integers of 18 digits, loses
// trailing digits while two of its integers still differ in them; the last integer left is
// rounded to nearest (ties to even) inside the interval (bounds included when v's significand
// is even, as a reader rounds ties to even).
char* fixed_shortest(char* first, double v) {
#ifndef __SIZEOF_INT128__
  (void)first, (void)v;
  return nullptr;
#else
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  const double a = std::fabs(v);
  if (!(a >= 1e-3 && a < 1e15)) return nullptr;  // also NaN
  const auto ieee_m = bits & ((std::uint64_t{1} << 52) - 1);
  const auto ieee_e = static_cast<int>((bits >> 52) & 0x7ff);
  const std::uint64_t m2 = ieee_m | (std::uint64_t{1} << 52);
  const int u = ieee_e - 1023;  // a in [2^u, 2^(u+1)), u in [-10, 49]
  if (u >= 0 && (m2 & ((std::uint64_t{1} << (52 - u)) - 1)) == 0) return nullptr;  // an integer
  const bool accept_bounds = (m2 & 1) == 0;
  const std::uint64_t mm_shift = ieee_m != 0 ? 1 : 0;  // ieee_e > 1 here
  // v = mv 2^e, the interval (mm 2^e, mp 2^e) with e = u - 54.
  const int e = u - 54;
  // est = floor(log10 a): floor(u log10 2) or one more, decided against 10^(t + 1) (the doubles
  // nearest 10^-3, 10^-2, 10^-1 lie above them, so the comparison is exact); q makes v 10^q an
  // integer of 18 digits (the interval then spans some 8 units or more).
  const int t = (u * 78913) >> 18;  // -4 to 14
  const int est = t + (a >= kPow10Double[t + 5] ? 1 : 0);
  const int q = 17 - est;  // 3 to 20 over the domain
  const int s = -(q + e);  // 2 to 44: v 10^q = mv 5^q / 2^s
  const U128 p5 = kPow5[q];
  const U128 pv = static_cast<U128>(4 * m2) * p5;
  const U128 pp = pv + 2 * p5;
  const U128 pm = pv - (1 + mm_shift) * p5;
  // x >> s and the low s bits for 0 < s < 64, the result below 2^64.
  auto shift = [s](U128 x) {
    const auto lo = static_cast<std::uint64_t>(x), hi = static_cast<std::uint64_t>(x >> 64);
    return (hi << (64 - s)) | (lo >> s);
  };
  const std::uint64_t mask = (std::uint64_t{1} << s) - 1;
  std::uint64_t vr = shift(pv);
  std::uint64_t vp = shift(pp);
  std::uint64_t vm = shift(pm);
  const std::uint64_t rr = static_cast<std::uint64_t>(pv) & mask;
  const std::uint64_t rp = static_cast<std::uint64_t>(pp) & mask;
  const std::uint64_t rm = static_cast<std::uint64_t>(pm) & mask;
  // The digit after vr's last one, and whether everything after that is zero.
  unsigned last = static_cast<unsigned>((rr * 10) >> s);
  bool vr_zeros = ((rr * 10) & mask) == 0;
  bool vm_zeros = accept_bounds && rm == 0;  // the lower bound is vm itself and allowed
  if (!accept_bounds && rp == 0) --vp;       // the upper bound itself is not allowed
  int removed = 0;
  // Two digits at a time while that is still allowed (the same steps as one at a time).
  while (vp / 100 > vm / 100) {
    vm_zeros = vm_zeros && vm % 100 == 0;
    const auto two = static_cast<unsigned>(vr % 100);
    vr_zeros = vr_zeros && last == 0 && two % 10 == 0;
    last = two / 10;
    vr /= 100, vp /= 100, vm /= 100, removed += 2;
  }
  while (vp / 10 > vm / 10) {
    vm_zeros = vm_zeros && vm % 10 == 0;
    vr_zeros = vr_zeros && last == 0;
    last = static_cast<unsigned>(vr % 10);
    vr /= 10, vp /= 10, vm /= 10, ++removed;
  }
  if (vm_zeros)
    while (vm % 10 == 0) {
      vr_zeros = vr_zeros && last == 0;
      last = static_cast<unsigned>(vr % 10);
      vr /= 10, vp /= 10, vm /= 10, ++removed;
    }
  if (vr_zeros && last == 5 && vr % 2 == 0) last = 4;  // an exact tie: to even
  const std::uint64_t out =
      vr + (((vr == vm && (!accept_bounds || !vm_zeros)) || last >= 5) ? 1 : 0);
  const int k = removed - q;  // |v| ~ out 10^k
  if (out % 10 == 0 || k >= 0) return nullptr;  // not expected; std::to_chars decides
  // n = the number of digits of out (out > 0), from its bit length.
  const int bit_length = 64 - __builtin_clzll(out);
  const int lg = (bit_length * 1233) >> 12;  // floor(log10 out) or one more
  const int n = lg - (out < kPow10[lg] ? 1 : 0) + 1;
  const int whole = n + k;  // digits before the point
  // The digits go right to left to their place: after "0.0..0" when |v| < 1, else one place
  // to the right of where they end up, the whole part then moved left over the point's place.
  char* o = first;
  if (v < 0) *o++ = '-';
  char* const d = whole > 0 ? o + 1 : o + 2 - whole;
  char* const end = d + n;
  {
    char* p = end;
    std::uint64_t x = out;
    while (x >= 100000000) {  // eight digits at a time, in 32-bit pieces
      const std::uint64_t hi = x / 100000000;
      const auto r = static_cast<std::uint32_t>(x - hi * 100000000);
      x = hi;
      const std::uint32_t r1 = r / 10000, r0 = r % 10000;
      p -= 8;
      std::memcpy(p, kDigitPairs + 2 * (r1 / 100), 2);
      std::memcpy(p + 2, kDigitPairs + 2 * (r1 % 100), 2);
      std::memcpy(p + 4, kDigitPairs + 2 * (r0 / 100), 2);
      std::memcpy(p + 6, kDigitPairs + 2 * (r0 % 100), 2);
    }
    auto y = static_cast<std::uint32_t>(x);
    while (y >= 100) {
      p -= 2;
      std::memcpy(p, kDigitPairs + 2 * (y % 100), 2);
      y /= 100;
    }
    if (y >= 10) {
      p -= 2;
      std::memcpy(p, kDigitPairs + 2 * y, 2);
    } else {
      *--p = static_cast<char>('0' + y);
    }
  }
  if (whole > 0) {
    for (int i = 0; i < whole; ++i) o[i] = o[i + 1];
    o[whole] = '.';
  } else {
    o[0] = '0';
    o[1] = '.';
    for (int z = 0; z < -whole; ++z) o[2 + z] = '0';
  }
  o = end;
  return o;
#endif
}

}  // namespace shortest_detail

char* write_shortest(char* first, double v) {
  if (char* end = shortest_detail::fixed_shortest(first, v)) return end;
  return std::to_chars(first, first + kShortestChars, v).ptr;
}

NumericTable parse_csv(std::string text, const std::string& source) {
  return parse_csv(std::make_shared<const FileBytes>(std::move(text)), source);
}

NumericTable parse_csv(std::shared_ptr<const FileBytes> bytes, const std::string& source) {
  NumericTable t;
  t.bytes = std::move(bytes);
  std::string_view text = t.bytes->view();
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte order mark
  if (text.size() > std::numeric_limits<std::uint32_t>::max())
    fail(source, "larger than 4 GiB", "split the file");
  // The numbers go straight into t.data (column-major), sized from the line count after the
  // header (a bound on the rows) and trimmed to the rows found at the end.
  Eigen::Index cap = 0;
  auto put_value = [&](std::size_t row, std::size_t col, double v) {
    const auto r = static_cast<Eigen::Index>(row);
    if (r >= cap) {  // not reached: the line count bounds the rows
      cap = std::max<Eigen::Index>(2 * cap, r + 1);
      t.data.conservativeResize(cap, t.data.cols());
    }
    t.data(r, static_cast<Eigen::Index>(col)) = v;
  };
  std::size_t nrows = 0;
  long line_no = 0;
  std::size_t pos = 0;
  bool have_header = false;
  while (pos <= text.size()) {
    std::size_t nl = text.find('\n', pos);
    if (nl == std::string_view::npos) nl = text.size();
    std::string_view line(text.data() + pos, nl - pos);
    pos = nl + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.find_first_not_of(" \t") == std::string_view::npos) {
      if (pos > text.size()) break;
      continue;
    }
    if (!have_header) {
      const std::vector<std::string> fields = split(line);
      double dummy;
      bool all_numeric = true;
      for (const auto& f : fields) all_numeric = all_numeric && parse_number(f, dummy);
      if (all_numeric)
        fail(at(source, line_no), "missing header: the first line holds numbers, not column names",
             "add a header line such as c1,c2,value");
      std::set<std::string> seen;
      for (std::size_t k = 0; k < fields.size(); ++k) {
        if (fields[k].empty())
          fail(at(source, line_no),
               "empty column name in header (column " + std::to_string(k + 1) + ")");
        if (!seen.insert(fields[k]).second)
          fail(at(source, line_no), "repeated column name '" + fields[k] + "' in header");
      }
      t.names = fields;
      have_header = true;
      // Room for every row at once (a query file of 10,000 rows would otherwise grow the
      // buffers a dozen times, copying them each time): the lines after the header.
      const std::size_t rest = std::min(pos, text.size());
      const auto lines =
          static_cast<std::size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(rest),
                                              text.end(), '\n')) +
          (rest < text.size() && text.back() != '\n' ? 1 : 0);
      cap = static_cast<Eigen::Index>(lines);
      t.data.resize(cap, static_cast<Eigen::Index>(fields.size()));
      t.row_spans.reserve(lines);
      continue;
    }
    // Data row: fields straight from the text, no per-field strings.
    const std::size_t ncol = t.names.size();
    std::size_t k = 0, start = 0;
    while (true) {
      // The common field, a plain number ending at a comma or at the line's end: from_chars
      // straight on the text gives the double parse_field would (a comma ends any number);
      // anything else (blanks, quotes, not finite, not a number) takes the general path below.
      if (k < ncol && start < line.size()) {
        const char* const b = line.data() + start;
        const char* const e = line.data() + line.size();
        if (*b != ' ' && *b != '\t' && *b != '"') {
          double v = 0;
          const auto [end, ec] = std::from_chars(b, e, v);
          if (ec == std::errc() && end != b && (end == e || *end == ',') && std::isfinite(v)) {
            put_value(nrows, k, v);
            ++k;
            if (end == e) break;
            start = static_cast<std::size_t>(end - line.data()) + 1;
            continue;
          }
        }
      }
      const std::size_t comma = line.find(',', start);
      const std::string_view f =
          line.substr(start, comma == std::string_view::npos ? line.npos : comma - start);
      if (k < ncol) {
        double v = 0;
        if (!parse_field(f, v)) {
          std::string shown(f);
          while (!shown.empty() && (shown.front() == ' ' || shown.front() == '\t'))
            shown.erase(0, 1);
          while (!shown.empty() && (shown.back() == ' ' || shown.back() == '\t')) shown.pop_back();
          if (shown.size() >= 2 && shown.front() == '"' && shown.back() == '"')
            shown = shown.substr(1, shown.size() - 2);
          // A ragged row is reported as such, before any bad number in it.
          const std::size_t nfields =
              static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
          if (nfields != ncol)
            fail(at(source, line_no), "ragged row: " + std::to_string(nfields) +
                                          " fields, the header has " + std::to_string(ncol));
          fail(at(source, line_no),
               "not a finite number in column '" + t.names[k] + "': '" + shown + "'");
        }
        put_value(nrows, k, v);
      }
      ++k;
      if (comma == std::string_view::npos) break;
      start = comma + 1;
    }
    if (k != ncol)
      fail(at(source, line_no),
           "ragged row: " + std::to_string(k) + " fields, the header has " + std::to_string(ncol));
    const auto begin = static_cast<std::uint32_t>(line.data() - t.bytes->view().data());
    t.row_spans.emplace_back(begin, begin + static_cast<std::uint32_t>(line.size()));
    ++nrows;
  }
  if (!have_header)
    fail(source, "empty file: no header and no data", "expected a header line such as c1,c2,value");
  if (nrows == 0) fail(source, "no data rows after the header");
  if (static_cast<Eigen::Index>(nrows) != t.data.rows())
    t.data.conservativeResize(static_cast<Eigen::Index>(nrows), t.data.cols());
  return t;
}

NumericTable read_csv(const std::filesystem::path& path) {
  return parse_csv(std::make_shared<const FileBytes>(path), path.string());
}

namespace {

// Distances are taken of the coordinates (the first `columns` columns): each within
// limits::kMaxCoordinate, so that squared differences summed stay finite (coordinates near 1e300
// gave an inf/inf bin index and a crash). Names the file, line and column.
void check_coordinates(const NumericTable& t, Eigen::Index columns, const std::string& source) {
  for (Eigen::Index c = 0; c < columns; ++c)
    for (Eigen::Index r = 0; r < t.data.rows(); ++r) {
      const double v = t.data(r, c);
      if (std::abs(v) <= limits::kMaxCoordinate) continue;
      const std::string_view text = t.bytes->view();
      const auto begin = t.row_spans[static_cast<std::size_t>(r)].first;
      const long line = 1 + static_cast<long>(std::count(text.begin(), text.begin() + begin, '\n'));
      char buf[kShortestChars];
      const std::string shown(buf, write_shortest(buf, v));
      fail(at(source, line),
           "column '" + t.names[static_cast<std::size_t>(c)] + "' = " + shown +
               ": coordinates must be within +-1e150 (distances are squared)",
           "rescale the coordinates (divide every coordinate column by the same constant)");
    }
}

}  // namespace

PointData read_points_csv(const std::filesystem::path& path) {
  NumericTable t = read_csv(path);
  if (t.names.size() < 2)
    fail(at(path.string(), 1), "wrong header: need at least 2 columns (c1..cD,value), got " +
                                   std::to_string(t.names.size()));
  PointData p;
  const Eigen::Index d = t.data.cols() - 1;
  check_coordinates(t, d, path.string());
  p.points = t.data.leftCols(d);
  p.values = t.data.col(d);
  p.names = std::move(t.names);
  return p;
}

Eigen::MatrixXd read_queries_csv(const std::filesystem::path& path, Eigen::Index expected_dim) {
  return read_queries_table(path, expected_dim).data;
}

NumericTable read_queries_table(const std::filesystem::path& path, Eigen::Index expected_dim) {
  NumericTable t = read_csv(path);
  if (expected_dim > 0 && t.data.cols() != expected_dim)
    fail(at(path.string(), 1),
         "wrong header: " + std::to_string(t.data.cols()) +
             " columns, the points have D = " + std::to_string(expected_dim),
         "a query file has the coordinate columns c1..cD only, no value");
  check_coordinates(t, t.data.cols(), path.string());
  return t;
}

}  // namespace gmi::geostat
