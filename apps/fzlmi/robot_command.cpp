// `fzlmi robot CONFIG [--q a,b,..] [--qd a,b,..]`: the terms of eq. (1) of the config's robot
// (any joint count: the two-link arm or a URDF arm) at one state, as JSON on standard output.
#include <cerrno>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "command.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/io/config.hpp"
#include "fzlmi/io/robot_config.hpp"
#include "fzlmi/robot/manipulator_report.hpp"

namespace fzlmi::app {
namespace {

struct RobotFlags {
  std::string config, q, qd;
};

/// "a,b,c" as n finite numbers (empty: zeros); InputError naming the flag otherwise.
Eigen::VectorXd ParseList(const std::string& text, int n, const std::string& flag) {
  if (text.empty()) return Eigen::VectorXd::Zero(n);
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
      throw InputError(flag + ": expected " + std::to_string(n) + " comma-separated finite numbers, got '" + text + "'");
    v.push_back(x);
  }
  if (!text.empty() && text.back() == ',')
    throw InputError(flag + ": expected " + std::to_string(n) + " comma-separated finite numbers, got '" + text + "'");
  if (static_cast<int>(v.size()) != n)
    throw InputError(flag + ": expected " + std::to_string(n) + " values (one per joint), got " + std::to_string(v.size()));
  return Eigen::Map<const Eigen::VectorXd>(v.data(), n);
}

int RunRobot(const RobotFlags& flags) {
  const io::Config config = io::Config::Load(flags.config);
  const io::ConfigNode root = config.Root();
  const std::unique_ptr<robot::Manipulator> model = io::ReadManipulator(root["robot"]);
  // Only the robot section is read; the others belong to other commands.
  for (const std::string& key : root.Keys())
    if (key != "robot") root.Skip(key);
  config.RejectUnknownKeys();
  const Eigen::VectorXd q = ParseList(flags.q, model->dof(), "--q");
  const Eigen::VectorXd qd = ParseList(flags.qd, model->dof(), "--qd");
  std::cout << robot::ManipulatorTermsJson(*model, q, qd) << "\n";
  return kExitOk;
}

std::function<int()> SetupRobot(CLI::App& parent) {
  auto* cmd = parent.add_subcommand("robot", "Print M, C, c, g, M^-1 and the coupling of the config's robot at one state (JSON)");
  auto flags = std::make_shared<RobotFlags>();
  cmd->add_option("CONFIG", flags->config, "YAML config with a robot section (two_link or urdf)")->required();
  cmd->add_option("--q", flags->q, "joint positions a,b,... (rad or m; default zeros)");
  cmd->add_option("--qd", flags->qd, "joint velocities a,b,... (default zeros)");
  return [flags] { return RunRobot(*flags); };
}

RegisterCommand reg("robot", SetupRobot);

}  // namespace
}  // namespace fzlmi::app
