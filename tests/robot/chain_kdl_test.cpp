// The chain dynamics (robot/chain_dynamics.hpp) of every shipped URDF against an independent
// implementation: Orocos KDL's ChainDynParam, with the KDL chain built by kdl_parser from the
// same file. KDL is the oracle only (never linked by the library).
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <filesystem>
#include <random>
#include <string>

#include "fzlmi/robot/chain_dynamics.hpp"
#include "fzlmi/robot/urdf_chain.hpp"

namespace fzlmi::robot {
namespace {

struct Shipped {
  const char* file;
  const char* base;
  const char* tip;
  int dof;
};

// Every URDF in data/robots/ (a new one is added here: UrdfKdl.EveryShippedFileIsListed).
const Shipped kShipped[] = {
    {"two_link_paper.urdf", "base_link", "link2", 2},
    {"three_joint_arm.urdf", "base_link", "tool", 3},
    {"puma560.urdf", "base_link", "link6", 6},
};

std::string Path(const char* file) { return std::string(FZLMI_SOURCE_DIR) + "/data/robots/" + file; }

/// max |a - b| / max(1, max |b|): the relative agreement the tests ask for.
double RelativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

class UrdfKdl : public ::testing::TestWithParam<Shipped> {};

TEST_P(UrdfKdl, InertiaCoriolisAndGravityAgreeWithKdlAtRandomStates) {
  const Shipped s = GetParam();
  ChainModel model = ReadUrdfChain(Path(s.file), s.base, s.tip);
  ASSERT_EQ(model.dof(), s.dof);
  // A gravity off the z axis, so that every component is exercised.
  model.gravity = Eigen::Vector3d(0.7, -1.3, -9.81);

  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromFile(Path(s.file), tree));
  KDL::Chain chain;
  ASSERT_TRUE(tree.getChain(s.base, s.tip, chain));
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), s.dof);
  KDL::ChainDynParam dyn(chain, KDL::Vector(model.gravity(0), model.gravity(1), model.gravity(2)));

  std::mt19937 rng(20261218);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), rate(-2.0, 2.0);
  const int n = s.dof;
  double worst_m = 0, worst_c = 0, worst_g = 0;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(n), qd(n);
    for (int i = 0; i < n; ++i) {
      q(i) = model.joints[i].type == ChainJointType::kPrismatic ? 0.15 * (1 + std::sin(angle(rng))) : angle(rng);
      qd(i) = rate(rng);
    }
    KDL::JntArray kq(n), kqd(n), kc(n), kg(n);
    kq.data = q;
    kqd.data = qd;
    KDL::JntSpaceInertiaMatrix kM(n);
    ASSERT_GE(dyn.JntToMass(kq, kM), 0);
    ASSERT_GE(dyn.JntToCoriolis(kq, kqd, kc), 0);
    ASSERT_GE(dyn.JntToGravity(kq, kg), 0);
    worst_m = std::max(worst_m, RelativeError(ChainInertia(model, q), kM.data));
    worst_c = std::max(worst_c, RelativeError(ChainCoriolis(model, q, qd), kc.data));
    worst_g = std::max(worst_g, RelativeError(ChainGravity(model, q), kg.data));
    // C(q, qd) qd from the Christoffel symbols is the same c.
    worst_c = std::max(worst_c, RelativeError(ChainCoriolisMatrix(model, q, qd) * qd, kc.data));
  }
  EXPECT_LT(worst_m, 1e-10) << s.file;
  EXPECT_LT(worst_c, 1e-10) << s.file;
  EXPECT_LT(worst_g, 1e-10) << s.file;
  RecordProperty("worst_M", std::to_string(worst_m));
  RecordProperty("worst_c", std::to_string(worst_c));
  RecordProperty("worst_g", std::to_string(worst_g));
  std::printf("%s: worst relative error M %.3g, c %.3g, g %.3g\n", s.file, worst_m, worst_c, worst_g);
}

INSTANTIATE_TEST_SUITE_P(Shipped, UrdfKdl, ::testing::ValuesIn(kShipped),
                         [](const ::testing::TestParamInfo<Shipped>& info) {
                           std::string n = info.param.file;
                           return n.substr(0, n.find('.'));
                         });

TEST(UrdfKdlFiles, EveryShippedFileIsListed) {
  int urdf_files = 0;
  for (const auto& e : std::filesystem::directory_iterator(std::string(FZLMI_SOURCE_DIR) + "/data/robots")) {
    if (e.path().extension() != ".urdf") continue;
    ++urdf_files;
    bool listed = false;
    for (const Shipped& s : kShipped) listed = listed || e.path().filename() == s.file;
    EXPECT_TRUE(listed) << e.path() << " is not checked against KDL";
  }
  EXPECT_EQ(urdf_files, static_cast<int>(std::size(kShipped)));
}

}  // namespace
}  // namespace fzlmi::robot
