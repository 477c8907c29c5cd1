# The paper's example (section 5): observer-based fuzzy adaptive control of the two-link arm.
# One file for every subcommand; `fzlmi simulate` reads robot, fuzzy, controller and simulation.
# Keys, units and defaults: docs/config.md.

robot:
  model: two_link
  variant: lagrangian          # lagrangian (energy-consistent, default) | paper (c2 exactly as printed)
  masses: [1.0, 1.0]           # m1, m2 (kg)
  lengths: [1.0, 1.0]          # l1, l2 (m)
  gravity: 9.81                # m/s^2
  tau_c:                       # tau_c,i = viscous_i qd_i + amplitude_i sin(frequency_i q_i)
    viscous: [1.0, 1.2]
    amplitude: [10.0, 5.0]
    frequency: [3.0, 2.0]
  tau_d:                       # tau_d,i = coulomb_i sign(qd_i)
    coulomb: [2.0, 1.0]
    sign_smoothing: 0.0        # 0: exact sign(); s > 0: tanh(qd / s)

# Fig. 2 (the membership functions) is not printed: these are fzlmi's choice, three Gaussian
# sets per variable, evenly spread over the range the section-5 runs visit.
fuzzy:
  normalized: true             # weighted-centre defuzzifier (4): the basis sums to one
  sets:
    position: {centers: [-2.0, 0.0, 2.0], widths: [1.0, 1.0, 1.0]}    # q1, q2 (rad)
    velocity: {centers: [-6.0, 0.0, 6.0], widths: [3.0, 3.0, 3.0]}    # qd1, qd2 (rad/s)
  f_inputs: [[q1, q2, qd2], [q1, q2, qd1]]   # (60), (61): 27 rules each
  g_inputs: [[q1, q2], [q1, q2]]             # (58), (59): 9 rules each

controller:
  K: [[16, 8], [16, 8]]        # K_i = [k_p k_d]: both poles of A_i - b_i K_i at -4
  L: [[50, 2500], [50, 2500]]  # L_i = [l_1 l_2]: observer polynomial s^2 + 50 s + 2500
  Q: 100                       # Q = 100 I_4 for P of (13)
  Q0: 100                      # Q0 = 100 I_4 for P0 of (44)
  gamma1: 1.0
  gamma2: 0.1
  f_M: 20.0
  # g_m, g_M: a number (every joint) or one per joint (paper-notes 8, docs/config.md), e.g. around
  # this arm's g_11 in [0.5, 1] and g_22 in [1, 2]: g_m: [0.5, 1.0], g_M: [1.0, 2.0]
  g_m: 0.5
  g_M: 2.5
  projection: standard         # standard (tangent) | printed (the factor ((1 + |Theta|) / M)^2 of (11)/(12))
  theta_g_bound: elementwise   # elementwise (every element in [g_m, g_M]) | frobenius (|Theta_g| <= g_M, as printed)

simulation:
  reference: regulation        # regulation | tracking
  set_point: [0.0, 0.0]        # q_r for regulation (rad)
  tracking:                    # q_r,i = offset_i + amplitude_i sin(frequency_i t)
    amplitude: [2.0, 2.0]
    frequency: [3.0, 3.0]
    offset: [0.0, 0.0]
  uncertainty: both            # none | tau_d | tau_c | both
  mode: observer               # observer (37) | state (9)
  t_end: 20.0                  # s
  dt: 1.0e-4                   # s (RK4 step)
  integrator: rk4              # rk4 | dopri5
  output_dt: 0.01              # s between rows of trajectory.csv
  divergence_limit: 1.0e6
  initial:
    x: [0.5, 2.0, -0.5, 1.0]       # [q1 qd1 q2 qd2](0)
    x_hat: [0.5, 0.0, -0.5, 0.0]   # observer state at t = 0
    theta_f: 0.0                   # every element of theta_f1, theta_f2
    theta_g: 1.0                   # every element of theta_g1, theta_g2: g_hat_ii(0) = 1 (docs/simulation.md)

# `fzlmi verify`: the campaign that checks a certificate on the closed loop (docs/verification.md).
verify:
  runs: 1000
  seed: 1
  bounds: corrected              # corrected (docs/derivation.md) | printed ((30)/(32), (51)/(52))
  initial_state:                 # box of x(0) = [q1 qd1 q2 qd2] around section 5's x(0)
    lower: [0.3, 1.5, -0.7, 0.5]
    upper: [0.7, 2.5, -0.3, 1.5]
  estimation_error:              # box of x(0) - x_hat(0) around section 5's [0 2 0 1]
    lower: [-0.05, 1.5, -0.05, 0.5]
    upper: [0.05, 2.5, 0.05, 1.5]
  set_point: {lower: [-1.5, -1.5], upper: [1.5, 1.5]}   # rad
  reference:
    sinusoids: 1                 # q_r,i = c_i + a_i sin(w_i t): what `fzlmi simulate` replays
    acceleration_fraction: [0.25, 1.0]   # of q0 (the certificate's bound on |qdd_r|)
    frequency: [0.3, 3.0]        # rad/s
    setpoint_probability: 0.3
  uncertainty_cases: [none, tau_d, tau_c, both]
  perturbation: {masses: 0.05, lengths: 0.05, coupling_extremes: true}

# The operating envelope of section 5's tracking test (docs/config.md, envelope): what an
# envelope certificate would be about. `fzlmi certify data/two_link_paper.yaml --condition
# ob_envelope` computes every premise over it and says why the paper's controller cannot be
# certified there (docs/derivation.md, "The envelope certificate").
envelope:
  position: {lower: [-2.6, -2.6], upper: [2.6, 2.6]}     # rad: q_r = 2 sin 3t plus the errors
  velocity: [9.0, 9.0]                                    # rad/s
  reference:
    class: bounded
    position: {lower: [-2.0, -2.0], upper: [2.0, 2.0]}   # 2 sin 3t
    velocity: [6.0, 6.0]
    acceleration: [18.0, 18.0]
  initial:
    tracking_error: {lower: [-0.5, 4.0, 0.5, 5.0], upper: [-0.5, 4.0, 0.5, 5.0]}     # x_r(0) - x(0) of section 5
    estimation_error: {lower: [0.0, 2.0, 0.0, 1.0], upper: [0.0, 2.0, 0.0, 1.0]}     # x(0) - x_hat(0) of section 5

# The set of the bounded varying terms zeta1 = Lambda1 K, Lambda1 = H [Theta_g Psi]^-1
# (paper-notes item 6), read by certify and design. With q1 in [0, pi], q2 = 0 and 9, 3, 3
# samples it is SPEC's paper:9,3,3 point for point (the arm's coupling depends on q1 - q2).
uncertainty_set:
  mode: grid                   # grid | vertex (the box bounding the grid's entries, with its vertices)
  coupling:
    source: model              # g_ij(q) = [M^-1(q)]_ij of the robot over the region
    q_min: [0.0, 0.0]          # rad
    q_max: [3.141592653589793, 0.0]
    samples: 9                 # per joint (a joint with q_min = q_max is held there)
  approximation_error:
    source: given              # given (eps0 below) | fitted (minimax fit of g-hat_ii to the model, docs/derivation.md)
    eps0: [0.1, 0.1]           # |eps_i| <= eps0_i: error of the fuzzy estimate of g_ii (assumed)
    # source: fitted computes eps0 instead (remove eps0): over q1, q2 in [-1, 1] it is (0.19, 0.39)
    # region: {q_min: [-1.0, -1.0], q_max: [1.0, 1.0], samples: 17}
    # recheck_refine: 4
    samples: 3
  inverse_gain_samples: 3      # d_i = 1/g-hat_ii in [1/g_M, 1/g_m]
  recheck: {refine: 2, random_samples: 1000, seed: 1}

certify:
  condition: obd               # sf (54) | ob57 ((57) as printed) | obd (re-derived, docs/derivation.md)
  route: synthesis             # synthesis (P, P0 by the LMI solver) | lyapunov (P, P0 of (13)/(44))
  scale: 1.0                   # factor on the uncertainty set to certify
  solver: barrier              # SDP solver of the synthesis route: barrier (LMI core) | csdp (peer)
  q0: 25.46                    # |qdd_r| <= q0: the tracking reference 2 sin(3t) per joint gives 18 sqrt(2)
  omega0: 10.0                 # |omega| <= omega0 (fuzzy error of f plus M^-1 tau_d): assumed, not computed
  scale_margin: {method: generalized_eigenvalue, tolerance: 1.0e-4, s_max: 1000}

# `fzlmi design`: the search of K and L (docs/usage.md, docs/design.md). The condition, the
# set and the factor to certify are certify's (certify.condition, uncertainty_set, certify.scale).
design:
  objective: scale_margin      # scale_margin (s*) | margin (t* at certify.scale) | bound (|e| bound, minimised)
  search:                      # box of each gain, one [min, max] row per joint (log coordinates)
    kp: [[1.0, 400.0], [1.0, 400.0]]
    kd: [[0.5, 100.0], [0.5, 100.0]]
    l1: [[1.0, 1000.0], [1.0, 1000.0]]        # observer gains (ignored for sf)
    l2: [[10.0, 1.0e6], [10.0, 1.0e6]]
  budget: 60                   # inner evaluations of the NLopt phases (global + local)
  seed: 1
  global: {algorithm: GN_DIRECT_L, fraction: 0.4}
  local: {algorithm: LN_BOBYQA, x_tolerance: 1.0e-4}
  inner_tolerance: 1.0e-3      # of s* during the search; the certificate uses certify.scale_margin.tolerance
  refine: {enabled: true, rounds: 2, max_points: 48, max_iterations: 60, barrier_weights: [0.1, 0.01, 0.001]}
