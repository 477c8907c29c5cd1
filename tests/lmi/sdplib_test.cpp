// `fzlmi sdp solve` on SDPLIB's control problems, hinf problems, truss problems and the four
// infeasible problems: published optima to their digits, honest statuses, verified
// certificates (see sdplib_cases.hpp). The problems marked `true` last are the current
// solver's known shortfalls (it stalls short of its tolerance, with the published digits).
#include "fzlmi/lmi/barrier_solver.hpp"
#include "fzlmi/lmi/sdpa_io.hpp"
#include "lmi/sdplib_cases.hpp"

namespace fzlmi::testing {
namespace {

using K = SdplibCase;

class Sdplib : public ::testing::TestWithParam<SdplibCase> {};

TEST_P(Sdplib, ReachesThePublishedAnswer) { CheckSdplibCase(GetParam()); }

INSTANTIATE_TEST_SUITE_P(
    Published, Sdplib,
    ::testing::Values(SdplibCase{"control1", K::kOptimum, "1.778463e+01", false},
                      SdplibCase{"control2", K::kOptimum, "8.300000e+00", false},
                      SdplibCase{"control3", K::kOptimum, "1.363327e+01", false, true},
                      SdplibCase{"hinf1", K::kOptimum, "2.0326e+00", false, true},
                      SdplibCase{"hinf2", K::kOptimum, "1.0967e+01", true},
                      SdplibCase{"hinf3", K::kOptimum, "5.69e+01", true},
                      SdplibCase{"hinf4", K::kOptimum, "2.74764e+02", false, true},
                      SdplibCase{"hinf5", K::kOptimum, "3.63e+02", true},
                      SdplibCase{"hinf6", K::kOptimum, "4.490e+02", true},
                      SdplibCase{"hinf7", K::kOptimum, "3.91e+02", true},
                      SdplibCase{"hinf8", K::kOptimum, "1.16e+02", true},
                      SdplibCase{"hinf9", K::kOptimum, "2.3625e+02", true},
                      SdplibCase{"hinf10", K::kOptimum, "1.09e+02", true},
                      SdplibCase{"hinf11", K::kOptimum, "6.59e+01", true},
                      SdplibCase{"hinf12", K::kOptimum, "2e-1", true},
                      SdplibCase{"hinf13", K::kOptimum, "4.6e+01", true},
                      SdplibCase{"hinf14", K::kOptimum, "1.30e+01", true},
                      SdplibCase{"hinf15", K::kOptimum, "2.5e+01", true},
                      SdplibCase{"infd1", K::kDualInfeasible, "", false},
                      SdplibCase{"infd2", K::kDualInfeasible, "", false},
                      SdplibCase{"infp1", K::kPrimalInfeasible, "", false},
                      SdplibCase{"infp2", K::kPrimalInfeasible, "", false},
                      SdplibCase{"truss1", K::kOptimum, "-8.999996e+00", false},
                      SdplibCase{"truss2", K::kOptimum, "-1.233804e+02", false},
                      SdplibCase{"truss3", K::kOptimum, "-9.109996e+00", false},
                      SdplibCase{"truss4", K::kOptimum, "-9.009996e+00", false},
                      SdplibCase{"truss6", K::kOptimum, "-9.01001e+02", false, true},
                      // truss7, control4: optimal at the default tolerances since the Schur
                      // factor from the QR of H stands in when the Cholesky of M fails (before:
                      // optimal_inaccurate at relative gap 2e-8 / 1.5e-7; CSDP 6.2 ends control4
                      // "Partial Success", SDPA 7 pFEAS). truss7 sits on the edge: on the AMD EPYC
                      // machine of 2026-12-18 the same build ends optimal_inaccurate at relative gap
                      // 9.9e-9 (43 iterations, the published digits), on the earlier machines
                      // optimal; so it is a known shortfall (either status, the digits required).
                      SdplibCase{"truss7", K::kOptimum, "-9.00001e+02", false, true},
                      SdplibCase{"control4", K::kOptimum, "1.979423e+01", false},
                      // control5: optimal (31 iterations) since kAuto keeps its block of 50
                      // (control-type coefficients, 8.7 % fill) dense and only the block of 25
                      // (one entry per coefficient) as entry lists; with both blocks as entry
                      // lists (the first kAuto rule, fill <= 10 %) it ended optimal_inaccurate at
                      // relative gap 5e-9, dual residual 1.9e-8 (docs/lmi-solver.md).
                      SdplibCase{"control5", K::kOptimum, "1.68836e+01", false},
                      SdplibCase{"truss5", K::kOptimum, "-1.326357e+02", false},
                      SdplibCase{"truss8", K::kOptimum, "-1.331146e+02", false}),
    SdplibCaseName);

TEST(SdplibDigits, LastDigitUnit) {
  EXPECT_DOUBLE_EQ(LastDigitUnit("1.778463e+01"), 1e-5);
  EXPECT_DOUBLE_EQ(LastDigitUnit("2e-1"), 1e-1);
  EXPECT_DOUBLE_EQ(LastDigitUnit("-9.01001e+02"), 1e-3);
  EXPECT_DOUBLE_EQ(LastDigitUnit("8.300000e+00"), 1e-6);
}

// The mechanism that solves control4: without the QR fallback (and without refining the
// directions against the operator) the same solve stalls short of the tolerances.
TEST(SdplibSchurFallback, Control4NeedsTheQrFactor) {
  namespace fs = std::filesystem;
  const fs::path f = fs::path(FZLMI_SHARED_DIR) / "sdplib" / "control4.dat-s";
  if (!fs::exists(f)) GTEST_SKIP() << "no " << f;
  const lmi::SdpProblem p = lmi::ReadSdpaFile(f);
  const auto with = lmi::BarrierSolver().Solve(p, lmi::SolveMode::kMinimiseObjective);
  EXPECT_EQ(with.summary.status, lmi::SolverStatus::kOptimal) << with.summary.FullReport();
  EXPECT_GT(with.summary.schur_qr_iterations, 0);
  lmi::BarrierSolverOptions o;
  o.schur_qr_fallback = false;
  o.direction_refinement_steps = 0;
  const auto without = lmi::BarrierSolver(o).Solve(p, lmi::SolveMode::kMinimiseObjective);
  EXPECT_NE(without.summary.status, lmi::SolverStatus::kOptimal) << without.summary.FullReport();
  EXPECT_EQ(without.summary.schur_qr_iterations, 0);
}

}  // namespace
}  // namespace fzlmi::testing
