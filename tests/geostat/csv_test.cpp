// The CSV reader on good and deliberately bad files (tests/data/geostat/): errors name file:line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "error_of.hpp"
#include "gmi/core/error.hpp"
#include "gmi/geostat/csv.hpp"
#include "test_paths.hpp"

namespace gg = gmi::geostat;
using gmi::test::error_of;
using ::testing::HasSubstr;

namespace {

std::string path(const std::string& name) {
  return gmi::test::fixture("geostat/" + name).string();
}

}  // namespace

TEST(GeostatCsv, ReadsAGoodFileWithCrlfAndBlankLines) {
  const auto p = gg::read_points_csv(path("good_crlf.csv"));
  ASSERT_EQ(p.points.rows(), 5);
  ASSERT_EQ(p.points.cols(), 2);
  EXPECT_EQ(p.names, (std::vector<std::string>{"x", "y", "z"}));
  EXPECT_EQ(p.values[2], 0.35);
  EXPECT_EQ(p.values[3], -4.0);
  EXPECT_EQ(p.values[4], 100.0);
  EXPECT_EQ(p.points(4, 1), 0.25);
}

TEST(GeostatCsv, ReadsReprNumbersExactly) {
  const auto t = gg::parse_csv("a,b\n0.724083290311424,0.2839208214328035\n", "mem");
  EXPECT_EQ(t.data(0, 0), 0.724083290311424);
  EXPECT_EQ(t.data(0, 1), 0.2839208214328035);
}

TEST(GeostatCsv, RaggedRow) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("ragged.csv")); }),
              HasSubstr("ragged.csv:4: ragged row: 2 fields, the header has 3"));
}

TEST(GeostatCsv, NotANumber) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("not_a_number.csv")); }),
              HasSubstr("not_a_number.csv:3: not a finite number in column 'value': 'abc'"));
}

TEST(GeostatCsv, InfiniteNumber) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("infinite.csv")); }),
              HasSubstr("infinite.csv:2: not a finite number in column 'value': 'inf'"));
}

TEST(GeostatCsv, MissingHeader) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("no_header.csv")); }),
              HasSubstr("no_header.csv:1: missing header"));
}

TEST(GeostatCsv, EmptyFile) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("empty.csv")); }),
              HasSubstr("empty.csv: empty file"));
}

TEST(GeostatCsv, HeaderOnly) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("header_only.csv")); }),
              HasSubstr("header_only.csv: no data rows"));
}

TEST(GeostatCsv, RepeatedName) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("repeated_name.csv")); }),
              HasSubstr("repeated_name.csv:1: repeated column name 'x'"));
}

TEST(GeostatCsv, EmptyName) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("empty_name.csv")); }),
              HasSubstr("empty_name.csv:1: empty column name in header (column 2)"));
}

TEST(GeostatCsv, PointsNeedAValueColumn) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("one_column.csv")); }),
              HasSubstr("one_column.csv:1: wrong header: need at least 2 columns"));
}

TEST(GeostatCsv, QueryOfTheWrongDimension) {
  EXPECT_THAT(error_of([] { gg::read_queries_csv(path("query_wrong_dim.csv"), 2); }),
              HasSubstr("query_wrong_dim.csv:1: wrong header: 1 columns, the points have D = 2"));
  EXPECT_EQ(gg::read_queries_csv(path("query.csv"), 2).rows(), 2);
}

TEST(GeostatCsv, MissingFile) {
  EXPECT_THAT(error_of([] { gg::read_points_csv(path("no_such_file.csv")); }),
              HasSubstr("no_such_file.csv"));
}
