#pragma once
// SDPLIB's control-engineering subset (../shared/sdplib/README.md) with its published optima,
// and the check that `fzlmi sdp solve` reaches each one (sdplib_test.cpp: the whole set takes
// about 20 s here, so there is no `long` part).
//
// What is asked of each problem:
// - kOptimum, well posed: status "optimal" (exit 0) and the objective c^T x equal to the
//   published value to its published digits: |obj - published| <= one unit of the last
//   published digit (SDPLIB's values are rounded or truncated to those digits).
// - kOptimum, ill posed (the hinf problems whose optimum is not attained or whose
//   feasible set has no interior; CSDP ends them with "partial success"): either "optimal"
//   with the published digits, or an honest non-optimal status (optimal_inaccurate,
//   numerical_failure, iteration_limit: exit 3). "optimal" with a wrong value is a failure.
// - kOptimum, known shortfall of the current solver (well posed, but the solver stalls short
//   of its tolerance; CSDP ends most of these with "partial success" too): the objective must
//   still reach the published digits and the status must be "optimal" or an honest
//   optimal_inaccurate / numerical_failure / iteration_limit; a non-optimal end is printed as "[ shortfall ]" so it
//   stays visible. These are open work for the solver, not accepted answers.
// - kPrimalInfeasible: status "infeasible" (exit 1) with a Farkas certificate that the
//   verification (which does not trust the solver) reports as certified.
// - kDualInfeasible: status "unbounded" (exit 1): the dual is infeasible.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <string>

#include "support/run_cli.hpp"

namespace fzlmi::testing {

struct SdplibCase {
  enum Kind { kOptimum, kPrimalInfeasible, kDualInfeasible };
  const char* name;
  Kind kind;
  const char* published;  ///< as printed in the README ("1.778463e+01"); "" for infeasible ones
  bool ill_posed;
  bool shortfall = false;
};

/// One unit of the last digit of a number printed as "d.ddde+XX" / "2e-1".
inline double LastDigitUnit(const std::string& s) {
  const auto e = s.find_first_of("eE");
  const std::string mant = s.substr(0, e);
  const int exp10 = e == std::string::npos ? 0 : std::atoi(s.c_str() + e + 1);
  const auto dot = mant.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mant.size() - dot - 1);
  return std::pow(10.0, exp10 - decimals);
}

inline void CheckSdplibCase(const SdplibCase& c) {
  namespace fs = std::filesystem;
  const fs::path f = fs::path(FZLMI_SHARED_DIR) / "sdplib" / (std::string(c.name) + ".dat-s");
  if (!fs::exists(f)) GTEST_SKIP() << "no " << f << " (../shared/sdplib holds SDPLIB)";
  const CliResult r = RunCli({"sdp", "solve", f.string(), "--json"});
  ASSERT_TRUE(r.status == 0 || r.status == 1 || r.status == 3) << "exit " << r.status << ": " << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  const std::string status = j["status"];
  std::cout << "[ sdplib ] " << c.name << ": " << status << ", objective " << j["objective"] << ", "
            << j["iterations"] << " iterations, " << j["solve_s"] << " s\n";
  switch (c.kind) {
    case SdplibCase::kOptimum: {
      const double pub = std::stod(c.published);
      const double unit = LastDigitUnit(c.published);
      if (c.ill_posed && status != "optimal") {
        EXPECT_TRUE(status == "numerical_failure" || status == "iteration_limit" || status == "optimal_inaccurate")
            << status;
        EXPECT_EQ(r.status, 3);
        break;
      }
      if (c.shortfall && status != "optimal") {
        std::cout << "[ shortfall ] " << c.name << ": " << status << " (" << j["message"] << "), relative gap "
                  << j["relative_gap"] << "\n";
        EXPECT_TRUE(status == "numerical_failure" || status == "iteration_limit" || status == "optimal_inaccurate")
            << status;
        EXPECT_EQ(r.status, 3);
        ASSERT_TRUE(j["objective"].is_number());
        EXPECT_LE(std::fabs(j["objective"].get<double>() - pub), unit * (1.0 + 1e-9))
            << c.name << ": objective " << j["objective"] << ", published " << c.published;
        break;
      }
      ASSERT_EQ(status, "optimal") << j.dump(1);
      EXPECT_EQ(r.status, 0);
      ASSERT_TRUE(j["objective"].is_number());
      const double obj = j["objective"].get<double>();
      EXPECT_LE(std::fabs(obj - pub), unit * (1.0 + 1e-9))
          << c.name << ": objective " << obj << ", published " << c.published << " (unit " << unit << ")";
      break;
    }
    case SdplibCase::kPrimalInfeasible:
      EXPECT_EQ(status, "infeasible") << j.dump(1);
      EXPECT_EQ(r.status, 1);
      EXPECT_EQ(j["verification"]["kind"], "farkas_certificate");
      EXPECT_EQ(j["verification"]["certified"], true) << j["verification"].dump(1);
      break;
    case SdplibCase::kDualInfeasible:
      EXPECT_EQ(status, "unbounded") << j.dump(1);
      EXPECT_EQ(r.status, 1);
      break;
  }
}

inline void PrintTo(const SdplibCase& c, std::ostream* os) { *os << c.name; }

inline std::string SdplibCaseName(const ::testing::TestParamInfo<SdplibCase>& info) { return info.param.name; }

}  // namespace fzlmi::testing
