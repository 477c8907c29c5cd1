// `fzlmi robot`: the terms of the config's robot at one state, as JSON, checked against the
// library's own models (the two-link arm's closed form, a URDF arm's chain dynamics).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>

#include "fzlmi/robot/chain_dynamics.hpp"
#include "fzlmi/robot/two_link_arm.hpp"
#include "fzlmi/robot/urdf_chain.hpp"
#include "support/files.hpp"
#include "support/run_cli.hpp"

namespace fzlmi::testing {
namespace {
namespace fs = std::filesystem;
using nlohmann::json;

Eigen::MatrixXd ToMatrix(const json& j) {
  Eigen::MatrixXd m(j.size(), j[0].size());
  for (std::size_t i = 0; i < j.size(); ++i)
    for (std::size_t k = 0; k < j[i].size(); ++k) m(i, k) = j[i][k].get<double>();
  return m;
}
Eigen::VectorXd ToVector(const json& j) {
  Eigen::VectorXd v(j.size());
  for (std::size_t i = 0; i < j.size(); ++i) v(i) = j[i].get<double>();
  return v;
}

TEST(RobotCommand, TwoLinkArmTermsAreTheClosedForm) {
  const CliResult r = RunCli({"robot", PaperConfig().string(), "--q", "0.5,-0.25", "--qd", "1,-2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["model"], "two_link/lagrangian");
  EXPECT_EQ(j["dof"], 2);
  EXPECT_TRUE(j["C"].is_null());
  const robot::TwoLinkArm arm{robot::TwoLinkArmOptions{}};
  const Eigen::Vector2d q(0.5, -0.25), qd(1, -2);
  Eigen::Matrix2d M;
  Eigen::Vector2d c, g;
  arm.Inertia(q, &M);
  arm.Coriolis(q, qd, &c);
  arm.Gravity(q, &g);
  EXPECT_LT((ToMatrix(j["M"]) - M).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ToVector(j["c"]) - c).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ToVector(j["g"]) - g).cwiseAbs().maxCoeff(), 1e-14);
  const Eigen::MatrixXd G = ToMatrix(j["M_inverse"]);
  EXPECT_LT((G * M - Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  ASSERT_EQ(j["coupling"].size(), 2u);
  for (const json& e : j["coupling"]) {
    EXPECT_NE(e["i"], e["j"]);
    EXPECT_EQ(e["value"].get<double>(), G(e["i"].get<int>(), e["j"].get<int>()));
  }
}

TEST(RobotCommand, UrdfArmTermsAreTheChainDynamics) {
  const fs::path dir = Scratch("robotcmd", "urdf");
  std::ofstream(dir / "arm.yaml") << "robot:\n  model: urdf\n  file: " << FZLMI_SOURCE_DIR
                                  << "/data/robots/three_joint_arm.urdf\n  base_link: base_link\n  tip_link: tool\n"
                                     "controller: {ignored: here}\n";
  const CliResult r = RunCli({"robot", (dir / "arm.yaml").string(), "--q", "0.3,-0.7,0.1", "--qd", "0.5,1,-0.2"});
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["model"], "urdf/three_joint_arm");
  const robot::ChainModel chain =
      robot::ReadUrdfChain(std::string(FZLMI_SOURCE_DIR) + "/data/robots/three_joint_arm.urdf", "base_link", "tool");
  const Eigen::Vector3d q(0.3, -0.7, 0.1), qd(0.5, 1, -0.2);
  EXPECT_LT((ToMatrix(j["M"]) - robot::ChainInertia(chain, q)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ToVector(j["c"]) - robot::ChainCoriolis(chain, q, qd)).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LT((ToVector(j["g"]) - robot::ChainGravity(chain, q)).cwiseAbs().maxCoeff(), 1e-13);
  EXPECT_LT((ToMatrix(j["C"]) * qd - ToVector(j["c"])).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(j["coupling"].size(), 6u);
  const Eigen::VectorXd eig = ToVector(j["M_eigenvalues"]);
  EXPECT_GT(eig(0), 0.0);
}

TEST(RobotCommand, BadFlagsAreExitTwoWithOneLine) {
  for (const std::vector<std::string>& flags :
       {std::vector<std::string>{"--q", "1,2,3"}, {"--q", "1,x"}, {"--qd", "1,nan"}, {"--q", "1,"}}) {
    std::vector<std::string> args = {"robot", PaperConfig().string()};
    args.insert(args.end(), flags.begin(), flags.end());
    const CliResult r = RunCli(args);
    EXPECT_EQ(r.status, 2) << flags[1] << ": " << r.err;
    EXPECT_EQ(LineCount(r.err), 1) << r.err;
    EXPECT_NE(r.err.find(flags[0] + ": expected"), std::string::npos) << r.err;
  }
}

}  // namespace
}  // namespace fzlmi::testing
