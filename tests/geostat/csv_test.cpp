// The CSV reader on good and deliberately bad files (tests/data/geostat/): errors name file:line.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>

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

// A UTF-8 byte order mark before the header is skipped (it made the first column's name
// "\xEF\xBB\xBFa"); row_text still gives the rows back as written.
TEST(GeostatCsv, ByteOrderMarkIsSkipped) {
  const auto t = gg::parse_csv("\xEF\xBB\xBF" "a,b\n1.5,2\n3,4\n", "mem");
  ASSERT_EQ(t.names.size(), 2u);
  EXPECT_EQ(t.names[0], "a");
  EXPECT_EQ(t.data(1, 0), 3.0);
  EXPECT_EQ(t.row_text(0), "1.5,2");
  EXPECT_EQ(t.row_text(1), "3,4");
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

// A plain number field is read straight from the line (one from_chars); blanks, quotes and a
// leading '+' take the general path; both give the same doubles, and the table holds exactly the
// rows found (blank lines, no final newline).
TEST(GeostatCsv, PlainAndGeneralFieldsReadAlike) {
  const auto t = gg::parse_csv("a,b,c\n 0.5,\"0.25\",+1e-3\n\n0.5,0.25,0.001\n\n\n-7,8e2,9", "mem");
  ASSERT_EQ(t.data.rows(), 3);
  ASSERT_EQ(t.data.cols(), 3);
  EXPECT_EQ(t.data(0, 0), 0.5);
  EXPECT_EQ(t.data(0, 1), 0.25);
  EXPECT_EQ(t.data(0, 2), 0.001);
  EXPECT_EQ(t.data.row(0), t.data.row(1));
  EXPECT_EQ(t.data(2, 0), -7.0);
  EXPECT_EQ(t.data(2, 1), 800.0);
  EXPECT_EQ(t.data(2, 2), 9.0);
  EXPECT_EQ(t.row_text(1), "0.5,0.25,0.001");
  EXPECT_EQ(t.row_text(2), "-7,8e2,9");
  EXPECT_THAT(error_of([] { gg::parse_csv("a,b\n1,2,\n", "mem"); }),
              HasSubstr("mem:2: ragged row: 3 fields, the header has 2"));
  EXPECT_THAT(error_of([] { gg::parse_csv("a,b\n1,inf\n", "mem"); }),
              HasSubstr("mem:2: not a finite number in column 'b': 'inf'"));
}

namespace {
std::string csv_test_shortest(double v) {
  char buf[gg::kShortestChars];
  return std::string(buf, gg::write_shortest(buf, v));
}
}  // namespace

// What `gmi geostat` prints: the shortest text that reads back to the same double (std::to_chars),
// fixed or scientific, whichever is shorter.
TEST(GeostatCsv, WriteShortestPrintsTheShortestRoundTrip) {
  EXPECT_EQ(csv_test_shortest(0.1), "0.1");
  EXPECT_EQ(csv_test_shortest(0.3), "0.3");
  EXPECT_EQ(csv_test_shortest(-0.25), "-0.25");
  EXPECT_EQ(csv_test_shortest(0.001), "0.001");
  EXPECT_EQ(csv_test_shortest(123.456), "123.456");
  EXPECT_EQ(csv_test_shortest(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(csv_test_shortest(0.05198815355131774), "0.05198815355131774");
  EXPECT_EQ(csv_test_shortest(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(csv_test_shortest(5e-4), "5e-04");  // shorter than 0.0005
  EXPECT_EQ(csv_test_shortest(0.00012345), "0.00012345");  // as long as 1.2345e-04: fixed
  EXPECT_EQ(csv_test_shortest(1e-7), "1e-07");
  EXPECT_EQ(csv_test_shortest(100000.0), "1e+05");
  EXPECT_EQ(csv_test_shortest(999999999999999.9), "999999999999999.9");
  for (const double v : {0.1 + 0.2, 1.0 / 3.0, 5e-4, 999999999999999.9, -1e-300}) {
    double back = 0;
    const std::string t = csv_test_shortest(v);
    std::from_chars(t.data(), t.data() + t.size(), back);
    EXPECT_EQ(back, v) << t;
  }
}
