#pragma once
/// @file
/// What `fzlmi verify` reads from a certificate.json (written by `fzlmi certify`, the design
/// library's CertificateToJson; key names in docs/config.md "certificate.json"): the verdict,
/// the condition, the scale, P, P0, K, L, the bounds with the decrease inequality they rest
/// on, and the inputs of the bounds. Reading only these keys keeps verify independent of
/// the rest of the certificate's report (re-checks, histories, points).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "fzlmi/design/certificate_status.hpp"
#include "fzlmi/design/condition.hpp"
#include "fzlmi/core/export.hpp"

FZLMI_PUBLIC_BEGIN

namespace fzlmi::certify {

struct CertificateView {
  design::CertificateStatus status = design::CertificateStatus::kNotCertified;
  std::vector<std::string> reasons;  ///< why not
  design::Condition condition = design::Condition::kObd;
  std::string condition_form;
  std::string route, mode, set;  ///< as the certificate words them (for reports; "" when absent)
  double scale = 1.0;   ///< the factor on the set that is certified
  double margin = 0.0;
  Eigen::MatrixXd P, P0, K, L;
  struct Bounds {
    bool available = false;
    std::string note;
    double e = 0.0, u = 0.0, z = 0.0;      ///< corrected ultimate bounds on |e|, |u|, |z|
    double printed_e = 0.0, printed_u = 0.0;  ///< (30)/(32) or (51)/(52)
    double lambda = 0.0;       ///< sf: lambda_1 of (29); obd: mu of (D10)
    double forcing = 0.0;      ///< sf: zeta2_0; obd: Gamma_0
    double v_theta_max = 0.0;
    double region_radius = 0.0;
  } bounds;
  struct Inputs {
    double g_m = 0.0, g_M = 0.0, f_M = 0.0, q0 = 0.0, omega0 = 0.0, gamma1 = 0.0, gamma2 = 0.0;
    /// Per-joint boxes of theta_g,i (bound_inputs.g_m_joint, g_M_joint); empty in a
    /// certificate without them: every joint has [g_m, g_M].
    Eigen::VectorXd g_m_joint, g_M_joint;
    int theta_g_elements = 0;
    bool elementwise = true;
  } bound_inputs;
  std::vector<std::string> assumptions;

  bool observer() const { return design::UsesObserver(condition); }
};

/// Parses certificate.json text. InputError "NAME: key 'bounds.e': ..." on malformed input.
CertificateView ReadCertificateJson(const std::string& text, const std::string& name);

}  // namespace fzlmi::certify

FZLMI_PUBLIC_END
