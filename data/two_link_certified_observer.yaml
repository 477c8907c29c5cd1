# A certified example (issue 12) of the observer-based controller: the paper's two-link arm
# (section 5) with the observer-based fuzzy adaptive controller (37) and the observer (33)-(34),
# over the envelope of data/two_link_certified.yaml (the state-feedback example). The observer
# must be much faster than the PD loop (L_i = [2000 10^6]: observer poles near -1000 against the
# loop's ~ -30 .. -700), and its LMIs are larger (z = (x-bar, e), blocks of 10, 37 variables):
# certifying takes about a minute on 2 cores (docs/performance.md). An operating envelope a user would
# accept: set-point regulation anywhere in a box, stated initial errors, the robot's masses,
# lengths and a payload known to within ranges, and the paper's disturbances tau_c, tau_d
# with coefficients known to +-10 %. `fzlmi certify data/two_link_certified_observer.yaml` proves
# that the real loop stays in the envelope, with bounds on |e| and |u| (docs/derivation.md,
# "The envelope certificate"); `fzlmi verify` checks every claim along runs drawn from it.
#
# Why these values (docs/derivation.md gives the numbers): the certificate treats the fuzzy
# estimates as what the projection guarantees (|f-hat| <= f_M, g-hat_i in [g_m,i, g_M,i]),
# so f_M is small and each joint's box [g_m,i, g_M,i] is +-5 % around the arm's g_ii near
# the upright pose; the PD gains are high because the coupling of this arm is strong
# (|g12| reaches g11) and the forcing sup |F + d| is about 40 rad/s^2 over the envelope.

robot:
  model: two_link
  variant: lagrangian
  masses: [1.0, 1.0]           # kg (section 5)
  lengths: [1.0, 1.0]          # m
  gravity: 9.81
  tau_c: {viscous: [1.0, 1.2], amplitude: [10.0, 5.0], frequency: [3.0, 2.0]}   # section 5
  tau_d: {coulomb: [2.0, 1.0], sign_smoothing: 0.0}                             # section 5

fuzzy:
  normalized: true             # the certificate needs |phi_i| <= 1 (paper-notes 2)

controller:
  K: [[10000, 400], [10000, 400]]
  L: [[2000, 1.0e6], [2000, 1.0e6]]   # the observer (33): s^2 + 2000 s + 10^6 per joint
  Q: 100
  Q0: 100
  gamma1: 1.0
  gamma2: 0.1
  f_M: 2.0
  g_m: [0.855, 1.71]           # per joint: +-5 % around 0.9 and 1.8 (g11, g22 near q1 = q2)
  g_M: [0.945, 1.89]
  projection: standard
  theta_g_bound: elementwise

simulation:
  mode: observer               # the certified loop: controller (37) with the observer (33)-(34)
  reference: regulation
  set_point: [0.2, -0.1]
  uncertainty: both
  t_end: 5.0
  dt: 1.0e-4
  initial:
    x: [0.18, 0.0, -0.08, 0.0]
    x_hat: [0.18, 0.0, -0.08, 0.0]
    theta_f: 0.0
    theta_g: [0.9, 1.8]

# The operating envelope (docs/config.md, envelope): what the certificate is about.
envelope:
  position: {lower: [-0.5, -0.5], upper: [0.5, 0.5]}      # rad: q(t) stays here (claimed)
  velocity: [4.0, 4.0]                                     # rad/s: |qd_i(t)| stays below (claimed)
  reference:
    class: set_point
    set_point: {lower: [-0.3, -0.3], upper: [0.3, 0.3]}   # rad
  initial:
    tracking_error: {lower: [-0.02, 0.0, -0.02, 0.0], upper: [0.02, 0.0, 0.02, 0.0]}   # e(0) = x_r(0) - x(0): at rest, within 0.02 rad of the set point
    estimation_error: {lower: [0.0, 0.0, 0.0, 0.0], upper: [0.0, 0.0, 0.0, 0.0]}       # x(0) - x_hat(0): the observer starts at the measured position, at rest
  parameters:
    masses: {lower: [0.98, 0.98], upper: [1.02, 1.02]}     # kg
    lengths: {lower: [0.99, 0.99], upper: [1.01, 1.01]}    # m
    payload: [0.0, 0.05]                                    # kg at the tip of link 2
  disturbances:
    terms: both
    tau_c:
      viscous: {lower: [0.9, 1.08], upper: [1.1, 1.32]}
      amplitude: {lower: [9.0, 4.5], upper: [11.0, 5.5]}
      frequency: {lower: [3.0, 2.0], upper: [3.0, 2.0]}
    tau_d:
      coulomb: {lower: [1.8, 0.9], upper: [2.2, 1.1]}

certify:
  condition: ob_envelope
  enclosure: {cells_per_joint: 12, relative_gap: 0.02}
  margins: [initial_error]
  margin_bisections: 3

verify:
  runs: 200
  seed: 1
