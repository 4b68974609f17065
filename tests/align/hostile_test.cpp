// Hostile DTW settings: max_run values that overflowed an int (1073741824) or asked for 448 GB
// (99999999), and problems whose path table would not fit, are refused before allocating.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gmi/align/dtw.hpp"
#include "gmi/core/error.hpp"

using ::testing::HasSubstr;

namespace {

std::string error_of(const gmi::align::DtwSettings& s, int tr, int ts) {
  try {
    s.validate(tr, ts);
  } catch (const gmi::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(HostileDtw, MaxRunIsBounded) {
  gmi::align::DtwSettings s;
  for (int bad : {0, 64, 99999999, 1073741824}) {
    s.max_run = bad;
    EXPECT_THAT(error_of(s, 100, 100),
                HasSubstr("max_run = " + std::to_string(bad) + " is invalid (hint: use 1 to 63"));
  }
  s.max_run = 63;
  EXPECT_EQ(error_of(s, 100, 100), "no error");
  // The largest max_run runs, and its path is valid (the state fits its byte).
  Eigen::MatrixXd cost = Eigen::MatrixXd::Ones(5, 80);
  const auto path = gmi::align::dtw(cost, s);
  std::string why;
  EXPECT_TRUE(gmi::align::check_path(path, 5, 80, s, &why)) << why;
}

TEST(HostileDtw, PathTableTooLargeIsRefused) {
  gmi::align::DtwSettings s;  // max_run 3: 7 bytes per cell
  EXPECT_THAT(error_of(s, 30000, 30000),
              HasSubstr("30000 x 30000 frames with max_run 3 need 6008 MiB of path table, more "
                        "than gmi allows (2048 MiB)"));
  EXPECT_EQ(error_of(s, 10000, 10000), "no error");
}
