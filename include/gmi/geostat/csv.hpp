#pragma once
// Small CSV reader for scattered data in the oracle's format: one header line of column names
// (any names, e.g. "c1,c2,value" or "x,y"), then one row of numbers per point, comma-separated,
// numbers as C/R/Python print them (repr, %.17g, inf/nan refused). Blank lines are skipped; a
// trailing "\r" is tolerated. Errors name file:line.

#include <Eigen/Core>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "gmi/core/io.hpp"

namespace gmi::geostat {

struct NumericTable {
  std::vector<std::string> names;  // header names, one per column
  Eigen::MatrixXd data;            // rows x columns
  // The text parsed (a file's bytes, mapped or read: gmi::FileBytes), and where each data row
  // stands in it (line end and a trailing "\r" left out): a command can give a row back exactly
  // as the user wrote it. Offsets fit 32 bits (inputs are at most kMaxInputBytes).
  std::shared_ptr<const FileBytes> bytes;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> row_spans;  // [begin, end) into the text
  std::string_view row_text(Eigen::Index row) const {
    const auto& [b, e] = row_spans[static_cast<std::size_t>(row)];
    return bytes->view().substr(b, e - b);
  }
};

// Parses CSV text; `source` names it in messages (a path). The bytes overload keeps `bytes` for
// row_text; the string one keeps the string. Throws gmi::Error "source:line: ..." for
// a missing header (first line numeric), empty or repeated names, ragged rows, non-numbers,
// no data rows.
NumericTable parse_csv(std::shared_ptr<const FileBytes> bytes, const std::string& source);
NumericTable parse_csv(std::string text, const std::string& source);
NumericTable read_csv(const std::filesystem::path& path);

struct PointData {
  Eigen::MatrixXd points;  // N x D
  Eigen::VectorXd values;  // N (empty when read without values)
  std::vector<std::string> names;
};

// "c1..cD,value": the last column is the value, D >= 1.
PointData read_points_csv(const std::filesystem::path& path);
// "c1..cD" with D == expected_dim (if > 0), else throws naming file:1.
Eigen::MatrixXd read_queries_csv(const std::filesystem::path& path, Eigen::Index expected_dim = 0);
// The same, with the rows' text (NumericTable::row_text).
NumericTable read_queries_table(const std::filesystem::path& path, Eigen::Index expected_dim = 0);

// Writes the shortest decimal that reads back to v (std::to_chars) at first and returns its end.
// `gmi geostat` prints with it.
inline constexpr int kShortestChars = 32;
char* write_shortest(char* first, double v);

}  // namespace gmi::geostat
