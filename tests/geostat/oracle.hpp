#pragma once
// Reading the gstat oracle (../shared/oracle/cases/<case>/): points, queries and the reference
// CSVs, which mix text columns (model, method, note) with numbers printed by %.17g.

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "gmi/geostat/csv.hpp"
#include "test_paths.hpp"

namespace gmi::test {

// A CSV as rows of named string fields.
struct TextTable {
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;

  double num(std::size_t row, const std::string& col) const {
    const auto& r = rows.at(row);
    auto it = r.find(col);
    if (it == r.end()) throw std::runtime_error("no column " + col);
    return std::stod(it->second);
  }
  // Rows whose column `col` equals `value`.
  std::vector<std::size_t> where(const std::string& col, const std::string& value) const {
    std::vector<std::size_t> out;
    for (std::size_t i = 0; i < rows.size(); ++i)
      if (rows[i].at(col) == value) out.push_back(i);
    return out;
  }
};

inline TextTable read_text_table(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  auto split = [](const std::string& line) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    std::string x;
    while (std::getline(ss, x, ',')) f.push_back(x);
    if (!line.empty() && line.back() == ',') f.emplace_back();
    return f;
  };
  TextTable t;
  std::string line;
  std::getline(in, line);
  t.header = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    auto f = split(line);
    std::map<std::string, std::string> row;
    // The note column may contain commas: everything past the header's width joins the last field.
    for (std::size_t k = 0; k < t.header.size() && k < f.size(); ++k) row[t.header[k]] = f[k];
    for (std::size_t k = t.header.size(); k < f.size(); ++k) row[t.header.back()] += "," + f[k];
    t.rows.push_back(std::move(row));
  }
  return t;
}

struct OracleCase {
  std::string name;
  std::filesystem::path dir;
  geostat::PointData points;
  Eigen::MatrixXd queries;
};

// Every case folder under ../shared/oracle/cases, sorted by name (fails if the folder is missing).
inline std::vector<OracleCase> oracle_cases() {
  std::vector<OracleCase> out;
  const auto root = shared("oracle/cases");
  for (const auto& e : std::filesystem::directory_iterator(root)) {
    if (!e.is_directory()) continue;
    OracleCase c;
    c.name = e.path().filename().string();
    c.dir = e.path();
    c.points = geostat::read_points_csv(e.path() / "points.csv");
    c.queries = geostat::read_queries_csv(e.path() / "query.csv", c.points.points.cols());
    out.push_back(std::move(c));
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  if (out.empty()) throw std::runtime_error("no oracle cases under " + root.string());
  return out;
}

}  // namespace gmi::test
