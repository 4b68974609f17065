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

#include "gmi/core/charconv.hpp"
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
  const auto [end, ec] = gmi::from_chars(f.data(), f.data() + f.size(), out);
  if (ec == std::errc() && end == f.data() + f.size()) return std::isfinite(out);
  return parse_number(std::string(f), out);
}

}  // namespace

char* write_shortest(char* first, double v) {
  return to_chars_shortest(first, first + kShortestChars, v);
}

NumericTable parse_csv(std::string text, const std::string& source) {
  return parse_csv(std::make_shared<const FileBytes>(std::move(text)), source);
}

namespace {

// Fills a NumericTable line by line: the header, then the data rows, whose numbers go straight
// into t.data (column-major), sized from the line count after the header (a bound on the rows)
// and trimmed to the rows found at the end.
struct CsvReader {
  NumericTable& t;
  const std::string& source;
  Eigen::Index cap = 0;
  std::size_t nrows = 0;

  void put_value(std::size_t row, std::size_t col, double v) {
    const auto r = static_cast<Eigen::Index>(row);
    if (r >= cap) {  // not reached: the line count bounds the rows
      cap = std::max<Eigen::Index>(2 * cap, r + 1);
      t.data.conservativeResize(cap, t.data.cols());
    }
    t.data(r, static_cast<Eigen::Index>(col)) = v;
  }

  // The header line; `rest` is where the text after it starts.
  void header(std::string_view line, long line_no, std::string_view text, std::size_t rest) {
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
    // Room for every row at once (a query file of 10,000 rows would otherwise grow the
    // buffers a dozen times, copying them each time): the lines after the header.
    rest = std::min(rest, text.size());
    const auto lines =
        static_cast<std::size_t>(std::count(text.begin() + static_cast<std::ptrdiff_t>(rest),
                                            text.end(), '\n')) +
        (rest < text.size() && text.back() != '\n' ? 1 : 0);
    cap = static_cast<Eigen::Index>(lines);
    t.data.resize(cap, static_cast<Eigen::Index>(fields.size()));
    t.row_spans.reserve(lines);
  }

  // Field f (column k) of a data row is not a finite number: a ragged row is reported as such,
  // before any bad number in it.
  [[noreturn]] void bad_field(std::string_view line, std::string_view f, std::size_t k,
                              long line_no) const {
    std::string shown(f);
    while (!shown.empty() && (shown.front() == ' ' || shown.front() == '\t')) shown.erase(0, 1);
    while (!shown.empty() && (shown.back() == ' ' || shown.back() == '\t')) shown.pop_back();
    if (shown.size() >= 2 && shown.front() == '"' && shown.back() == '"')
      shown = shown.substr(1, shown.size() - 2);
    const std::size_t ncol = t.names.size();
    const std::size_t nfields =
        static_cast<std::size_t>(std::count(line.begin(), line.end(), ',')) + 1;
    if (nfields != ncol)
      fail(at(source, line_no), "ragged row: " + std::to_string(nfields) +
                                    " fields, the header has " + std::to_string(ncol));
    fail(at(source, line_no),
         "not a finite number in column '" + t.names[k] + "': '" + shown + "'");
  }

  // A data row: fields straight from the text, no per-field strings.
  void row(std::string_view line, long line_no) {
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
          const auto [end, ec] = gmi::from_chars(b, e, v);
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
        if (!parse_field(f, v)) bad_field(line, f, k, line_no);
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
};

}  // namespace

NumericTable parse_csv(std::shared_ptr<const FileBytes> bytes, const std::string& source) {
  NumericTable t;
  t.bytes = std::move(bytes);
  std::string_view text = t.bytes->view();
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte order mark
  if (text.size() > std::numeric_limits<std::uint32_t>::max())
    fail(source, "larger than 4 GiB", "split the file");
  CsvReader reader{t, source};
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
      reader.header(line, line_no, text, pos);
      have_header = true;
      continue;
    }
    reader.row(line, line_no);
  }
  if (!have_header)
    fail(source, "empty file: no header and no data", "expected a header line such as c1,c2,value");
  if (reader.nrows == 0) fail(source, "no data rows after the header");
  if (static_cast<Eigen::Index>(reader.nrows) != t.data.rows())
    t.data.conservativeResize(static_cast<Eigen::Index>(reader.nrows), t.data.cols());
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
