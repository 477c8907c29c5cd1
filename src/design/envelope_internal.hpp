#pragma once
// Internal pieces of the envelope certificate (src/design/envelope_certificate.cpp), in a
// header so that tests can check them one by one (tests/design/envelope_certificate_test.cpp).

#include <Eigen/Core>
#include <vector>

#include "fzlmi/design/envelope_certificate.hpp"
#include "fzlmi/lmi/lmi_problem.hpp"

namespace fzlmi::design::internal {

/// One vertex of the enclosed (G, D) box of a cell: G (n x n, symmetric) and d = diag(D).
struct EnvelopeVertex {
  Eigen::MatrixXd G;
  Eigen::VectorXd d;
};

/// Every vertex of every cell: the entries G_ij (i <= j) at their interval ends, times
/// every d_i at the ends of [d_min_i, d_max_i]. The conditions are multi-affine in these
/// entries, so holding at the vertices is holding over each cell's box.
std::vector<EnvelopeVertex> VertexSet(const std::vector<robot::InputMatrixCell>& cells, const Eigen::VectorXd& d_min,
                                      const Eigen::VectorXd& d_max);

/// The constant data of the error dynamics z-dot = A_cl(E) z + B_a a + B_r r.
struct ErrorDynamics {
  EnvelopeLoop loop = EnvelopeLoop::kObserver;
  int n = 0;
  int size = 0;  ///< 4n (observer) or 2n
  LoopMatrices m;
  Eigen::MatrixXd Ba, Br;  ///< size x n
  /// Rows of z holding e (2n x size), and the map z -> K e-hat (n x size).
  Eigen::MatrixXd Ce, Ku;
  /// Index in z of e_q,i (position error of joint i): 2i (+ 2n for the observer).
  int ErrorIndex(int coordinate) const { return (loop == EnvelopeLoop::kObserver ? 2 * n : 0) + coordinate; }
  static ErrorDynamics Make(EnvelopeLoop loop, const Gains& gains);
  /// A_cl(E): observer [[A0 + B E K, B K + B E K], [-B K - B E K, Ac - B E K]];
  /// state feedback Ac - B E K.
  Eigen::MatrixXd Closed(const Eigen::MatrixXd& E) const;
};

/// E = s (G D - I) at a vertex.
Eigen::MatrixXd InputGainError(const EnvelopeVertex& v, double scale);

/// The negated vertex block of the decrease condition at (P, alpha, beta_a, beta_r):
/// -[[A^T P + P A + alpha P, a0 P B_a, q0 P B_r], [., -beta_a I, 0], [., 0, -beta_r I]]
/// (the r part only when q0 > 0), computed in ball arithmetic from the exact vertex data;
/// returns its midpoint and a rigorous radius.
void DecreaseBlock(const ErrorDynamics& dyn, const EnvelopeVertex& v, double scale, const Eigen::MatrixXd& P,
                   double alpha, double beta_a, double beta_r, double a0, double q0, Eigen::MatrixXd* mid,
                   Eigen::MatrixXd* radius);

/// Rigorous smallest eigenvalue over every vertex's negated decrease block.
double VerifyDecrease(const ErrorDynamics& dyn, const std::vector<EnvelopeVertex>& vertices, double scale,
                      const EllipsoidClaim& claim, double a0, double q0, int* blocks);

/// The smallest b (up to a relative 1e-9) with max over {z^T P z <= 1} of |C z| <= b,
/// proved: [[b^2 I, C], [C^T, P]] > 0 is verified. +inf if no b is proved.
double ProvedReach(const Eigen::MatrixXd& P, const Eigen::MatrixXd& C);

/// Rigorous upper bound of z^T P z over the vertices of the box [lo, hi].
double MaxOverBoxVertices(const Eigen::MatrixXd& P, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);

/// The certificate rebuilt from the premises of (envelope, controller) around the
/// ellipsoids (P, alpha, beta) of `claimed`: verified again, every bound recomputed, the
/// verdict decided again. Nothing else of `claimed` is read.
EnvelopeCertificate ReverifyClaims(const EnvelopeCertificate& claimed, const OperatingEnvelope& envelope,
                                   const ControllerBounds& controller, const EnvelopeCertifyOptions& options);

/// Whether the envelope of `base` with `quantity` scaled by `factor` certifies at the
/// alphas of `base` (what a physical margin claims).
bool MarginCertifies(const EnvelopeCertificate& base, const std::string& quantity, double factor,
                     const EnvelopeCertifyOptions& options);

/// The vertex set with the parts of E = G D - I scaled: G'_ij = s_coupling G_ij (i != j),
/// G'_ii = (1 + s_input_gain (G_ii d_i - 1)) / d_i, so that G' D - I has the coupling times
/// s_coupling and the diagonal times s_input_gain (the s* diagnostics).
std::vector<EnvelopeVertex> ScaledParts(const std::vector<EnvelopeVertex>& vertices, double s_coupling,
                                        double s_input_gain);

/// Whether the invariant ellipsoid of `base` holds with `part` of E scaled by `factor`
/// (UncertaintyScale): the premises of `base`, its invariant alpha, everything else solved
/// and verified again.
bool UncertaintyScaleHolds(const EnvelopeCertificate& base, const std::string& part, double factor,
                           const EnvelopeCertifyOptions& options);
/// The same, the first solve's block generation seeded with `warm` (updated).
bool UncertaintyScaleHoldsFrom(const EnvelopeCertificate& base, const std::string& part, double factor,
                               const EnvelopeCertifyOptions& options, std::vector<int>* warm);

}  // namespace fzlmi::design::internal
