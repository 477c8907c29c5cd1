#include "fzlmi/robot/manipulator_report.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "core/json_eigen.hpp"
#include "fzlmi/core/error.hpp"
#include "fzlmi/robot/serial_arm.hpp"

namespace fzlmi::robot {

std::string ManipulatorTermsJson(const Manipulator& model, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  using Json = nlohmann::ordered_json;
  const int n = model.dof();
  auto check = [&](const Eigen::VectorXd& v, const char* what) {
    if (v.size() != n)
      throw InputError(std::string(what) + ": " + std::to_string(v.size()) + " values for the " + std::to_string(n) +
                       " joints of " + model.name());
    if (!v.allFinite()) throw InputError(std::string(what) + ": every value must be finite");
  };
  check(q, "q");
  check(qd, "qd");
  Eigen::MatrixXd M(n, n);
  Eigen::VectorXd c(n), g(n);
  model.Inertia(q, &M);
  model.Coriolis(q, qd, &c);
  model.Gravity(q, &g);
  const Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) throw NumericalError(model.name() + ": M(q) is not positive definite at this q");
  const Eigen::MatrixXd G = llt.solve(Eigen::MatrixXd::Identity(n, n));
  Json j;
  j["model"] = model.name();
  j["dof"] = n;
  j["q"] = internal::Vector<Json>(q);
  j["qd"] = internal::Vector<Json>(qd);
  j["M"] = internal::Matrix<Json>(M);
  if (const auto* arm = dynamic_cast<const SerialArm*>(&model)) j["C"] = internal::Matrix<Json>(arm->CoriolisMatrix(q, qd));
  else j["C"] = nullptr;
  j["c"] = internal::Vector<Json>(c);
  j["g"] = internal::Vector<Json>(g);
  j["M_inverse"] = internal::Matrix<Json>(G);
  Json coupling = Json::array();
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      if (i != k) coupling.push_back(Json{{"i", i}, {"j", k}, {"value", internal::Number<Json>(G(i, k))}});
  j["coupling"] = coupling;
  j["M_eigenvalues"] = internal::Vector<Json>(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(M, Eigen::EigenvaluesOnly).eigenvalues());
  return j.dump(2);
}

}  // namespace fzlmi::robot
