// internal::NumberText: the one form of a number in messages and reports.
#include "core/number_text.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace fzlmi::internal {
namespace {

TEST(NumberText, SignificantDigitsInTheShorterNotation) {
  EXPECT_EQ(NumberText(0.1), "0.1");
  EXPECT_EQ(NumberText(1.0 / 3.0), "0.333333");
  EXPECT_EQ(NumberText(1.0 / 3.0, 3), "0.333");
  EXPECT_EQ(NumberText(123456789.0), "1.23457e+08");
  EXPECT_EQ(NumberText(1e-7, 4), "1e-07");
  EXPECT_EQ(NumberText(-2.5), "-2.5");
  EXPECT_EQ(NumberText(25.4648, 4), "25.46");
}

TEST(NumberText, NonFiniteValuesAreSpelledOut) {
  EXPECT_EQ(NumberText(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(NumberText(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(NumberText(std::nan("")), "nan");
}

}  // namespace
}  // namespace fzlmi::internal
