// design/abs_max_search (SupAbs, src/design/abs_max_search.hpp): rigorous upper bounds on
// sup |h| over a box with suprema known by hand (endpoints, negative functions, point
// dimensions, constants), the lower bound attained at the witness, seeds, the budget, and
// the checks of its arguments with their messages. (A 2-d enclosure against dense samples and
// the non-finite box are in envelope_fits_test.cpp.)
#include "design/abs_max_search.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "fzlmi/core/error.hpp"
#include "support/errors.hpp"

namespace fzlmi::design {
namespace {

using fzlmi::internal::Ball;
using internal::AbsMaxResult;
using internal::SupAbs;
using testing::InputErrorOf;

const internal::BallFunction kSquareMinus2 = [](const std::vector<Ball>& v) { return v[0] * v[0] - Ball(2.0); };

TEST(SupAbs, EndpointMaximumOfAParabola) {
  // |x^2 - 2| on [0, 3]: 2 at x = 0, 0 at sqrt 2, 7 at x = 3.
  const AbsMaxResult r = SupAbs({0.0}, {3.0}, kSquareMinus2, 1e-3, 100000, {"x"});
  EXPECT_TRUE(r.converged);
  EXPECT_GE(r.upper, 7.0);
  EXPECT_LE(r.lower, 7.0);
  EXPECT_LE(r.upper - r.lower, 1e-3 * r.upper);
  ASSERT_EQ(r.witness.size(), 1u);
  EXPECT_GT(r.witness[0], 2.99);
  // The witness attains the lower bound.
  EXPECT_GE(std::abs(r.witness[0] * r.witness[0] - 2.0), r.lower * (1 - 1e-15));
  EXPECT_GE(r.boxes, 1);
}

TEST(SupAbs, NegativeValuesCountByTheirMagnitude) {
  // h = -(x + 1) on [0, 1]: |h| <= 2, attained at x = 1.
  const auto h = [](const std::vector<Ball>& v) { return Ball(-1.0) - v[0]; };
  const AbsMaxResult r = SupAbs({0.0}, {1.0}, h, 1e-4, 10000, {"x"});
  EXPECT_TRUE(r.converged);
  EXPECT_GE(r.upper, 2.0);
  EXPECT_LE(r.upper, 2.0 * (1 + 1e-4) + 1e-12);
  EXPECT_GT(r.lower, 2.0 * (1 - 1e-4));
  EXPECT_LE(r.lower, 2.0);
}

TEST(SupAbs, APointDimensionIsNeverSplit) {
  // h = x y with y = 3 fixed, x in [1, 2]: sup = 6; every witness keeps y = 3.
  const auto h = [](const std::vector<Ball>& v) { return v[0] * v[1]; };
  const AbsMaxResult r = SupAbs({1.0, 3.0}, {2.0, 3.0}, h, 1e-6, 100000, {"x", "y"});
  EXPECT_TRUE(r.converged);
  ASSERT_EQ(r.witness.size(), 2u);
  EXPECT_EQ(r.witness[1], 3.0);
  EXPECT_GE(r.upper, 6.0);
  EXPECT_NEAR(r.lower, 6.0, 1e-5);
}

TEST(SupAbs, AConstantConvergesOnTheRootBox) {
  const auto h = [](const std::vector<Ball>&) { return Ball(5.0); };
  const AbsMaxResult r = SupAbs({-1.0, 0.0}, {1.0, 10.0}, h, 1e-9, 100, {});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.boxes, 1);
  EXPECT_EQ(r.upper, 5.0);
  EXPECT_EQ(r.lower, 5.0);
  EXPECT_EQ(r.witness, (std::vector<double>{0.0, 5.0}));  // the root's midpoint
}

TEST(SupAbs, ASeedAtTheMaximumIsTheWitnessAndPrunes) {
  // h = x on [-1, 2]: sup = 2 at x = 2 (not the midpoint of any box until the very end).
  const auto h = [](const std::vector<Ball>& v) { return v[0]; };
  const AbsMaxResult plain = SupAbs({-1.0}, {2.0}, h, 1e-6, 100000, {"x"});
  const AbsMaxResult seeded = SupAbs({-1.0}, {2.0}, h, 1e-6, 100000, {"x"}, {{0.5}, {2.0}});
  EXPECT_TRUE(seeded.converged);
  EXPECT_EQ(seeded.witness, (std::vector<double>{2.0}));
  EXPECT_EQ(seeded.lower, 2.0);
  EXPECT_GE(seeded.upper, 2.0);
  EXPECT_LE(seeded.boxes, plain.boxes);
  EXPECT_GE(plain.upper, 2.0);
  EXPECT_LT(plain.lower, 2.0);  // only midpoints: approaches 2 from below
}

TEST(SupAbs, TheBudgetIsKeptAndTheBoundStaysValid) {
  const AbsMaxResult one = SupAbs({0.0}, {3.0}, kSquareMinus2, 1e-9, 1, {"x"});
  EXPECT_EQ(one.boxes, 1);
  EXPECT_FALSE(one.converged);
  EXPECT_GE(one.upper, 7.0);
  // The root's midpoint 1.5: |2.25 - 2| = 0.25.
  EXPECT_EQ(one.witness, (std::vector<double>{1.5}));
  EXPECT_NEAR(one.lower, 0.25, 1e-15);
  for (const int budget : {2, 3, 10, 11}) {
    const AbsMaxResult r = SupAbs({0.0}, {3.0}, kSquareMinus2, 1e-12, budget, {"x"});
    EXPECT_LE(r.boxes, budget);
    EXPECT_GE(r.upper, 7.0);
    EXPECT_GE(r.upper, r.lower);
  }
}

TEST(SupAbs, UnnamedDimensionsAreNamedByPosition) {
  const auto h = [](const std::vector<Ball>& v) { return Ball(1.0) / (v[1] - Ball(0.5)); };
  try {
    SupAbs({0.0, 0.0}, {1.0, 1.0}, h, 0.01, 50, {});
    FAIL() << "expected NumericalError";
  } catch (const NumericalError& e) {
    EXPECT_NE(std::string(e.what()).find("x1 in ["), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("x2 in ["), std::string::npos) << e.what();
  }
}

TEST(SupAbs, RefusesBadArgumentsWithAReason) {
  const auto h = [](const std::vector<Ball>& v) { return v[0]; };
  EXPECT_EQ(InputErrorOf([&] { SupAbs({}, {}, h, 0.1, 10, {}); }), "sup |h|: the box needs matching, non-empty ends");
  EXPECT_EQ(InputErrorOf([&] { SupAbs({0, 0}, {1}, h, 0.1, 10, {}); }),
            "sup |h|: the box needs matching, non-empty ends");
  EXPECT_EQ(InputErrorOf([&] { SupAbs({0, 2}, {1, 1}, h, 0.1, 10, {}); }),
            "sup |h|: dimension 2 is empty or not finite");
  EXPECT_EQ(InputErrorOf([&] { SupAbs({0, 0}, {1, INFINITY}, h, 0.1, 10, {}); }),
            "sup |h|: dimension 2 is empty or not finite");
  for (const double gap : {0.0, 1.0, -0.5})
    EXPECT_EQ(InputErrorOf([&] { SupAbs({0}, {1}, h, gap, 10, {}); }),
              "sup |h|: need 0 < relative_gap < 1 and max_boxes >= 1")
        << gap;
  EXPECT_EQ(InputErrorOf([&] { SupAbs({0}, {1}, h, 0.1, 0, {}); }),
            "sup |h|: need 0 < relative_gap < 1 and max_boxes >= 1");
  EXPECT_EQ(InputErrorOf([&] { SupAbs({0}, {1}, h, 0.1, 10, {}, {{0.5, 0.5}}); }),
            "sup |h|: a seed has the wrong dimension");
  EXPECT_EQ(InputErrorOf([&] { SupAbs({0}, {1}, h, 0.1, 10, {}, {{1.5}}); }), "sup |h|: a seed lies outside the box");
}

}  // namespace
}  // namespace fzlmi::design
