// design::ApproximationSource: the words certificate.json writes for where eps0 came from.
#include "fzlmi/design/approximation_error.hpp"

#include <gtest/gtest.h>

#include "support/errors.hpp"

namespace fzlmi::design {
namespace {

TEST(ApproximationSource, WordsParseBackAndOthersAreRefusedNamingTheKey) {
  for (ApproximationSource s : {ApproximationSource::kGiven, ApproximationSource::kFitted, ApproximationSource::kSpecGrid,
                                ApproximationSource::kNotRecorded})
    EXPECT_EQ(ParseApproximationSource(ToString(s), "k"), s);
  EXPECT_STREQ(ToString(ApproximationSource::kSpecGrid), "spec_grid");
  EXPECT_EQ(testing::InputErrorOf([] { ParseApproximationSource("Fitted", "certificate: key 'approximation_error.source'"); }),
            "certificate: key 'approximation_error.source': expected given, fitted, spec_grid or not_recorded, got "
            "'Fitted'");
  // A report defaults to the config's own eps0.
  EXPECT_EQ(ApproximationErrorReport().source, ApproximationSource::kGiven);
}

}  // namespace
}  // namespace fzlmi::design
