//! The spec schema of each command that reads a spec file, shown by its
//! `--help` (`-h` gives the short form): the keys, what they mean, and the
//! example file to start from.

/// `fdcert certify --help`.
pub(super) const CERTIFY: &str = "\
SPEC (TOML, or JSON with a .json extension; start from examples/certify_ar1.toml):
  title = \"…\"                     optional
  [residual]                      x⁺ = A x + B [w; f], r = C x + D [w; f]: a, b, c, d (arrays of rows), dt
                                  inputs: unit white noise channels, the fault channel last; dt = 1/rate_hz
                                  optional e (rows): the descriptor system E x⁺ = A x + B u of FDITOOLS or
                                  FaultDetectionTools.jl, E invertible or singular of index one (docs/import.md)
  [uncertainty] ranges            optional: [lower, upper] per real parameter δ; the first inputs and
                                  outputs of the residual model are the Δ channels
  [analysis]                      optional: grid_points (101), refine (true), envelope_tol (1e-6)
  [fault] kind = \"bias\", size     or kind = \"ramp\", slope (f = slope·(i+1) in frame i after the failure)
  [decision] threshold = H        |r| > H in the residual's units; or optimize = true; optional window = L:
                                  the windowed likelihood-ratio test, |mean of the last L frames of r| > H;
                                  optional persistence = m: the alarm after m exceedances in a row
  [timing] rate_hz, hours, n0     N = hours·3600·rate_hz frames; n0 bad frames in a row fail the system
  [architecture] kind = \"duplex\", primary_mtbf_hours, backup_mtbf_hours; optional primary_weibull_beta,
                                  backup_weibull_beta, common_cause_mtbf_hours, requirement_per_hour,
                                  inspection_interval_flights (M: flights of `hours` between inspections;
                                  the requirement then applies to the average per flight hour over them)
docs/certify.md has every key, the methods and their accuracy.";

/// `fdcert analyze --help`.
pub(super) const ANALYZE: &str = "\
SPEC (TOML or JSON; start from examples/pitot.toml or examples/plant_filter.toml):
  title, horizon (last step k), every (report stride, 1), thresholds = [ε, …] (an ε may be a list ε_0, ε_1, …
                                  per step, the last held beyond it)
  algorithm = \"auto\"              or superposition, shift, restricted, general-chain (Wheeler et al. Table I)
  bound = 1e-9                    optional: bounded mode, every metric within the bound; exact when absent
  [decision] kind = \"persistence\", m   optional: alarm after m exceedances in a row; or kind = \"up-down\",
                                  up, down, trip, cap (a counter; alarm while it is >= trip); exact for a
                                  residual white given the mode sequence; otherwise bounds (both rules);
                                  or kind = \"windowed-likelihood-ratio\", window = L:
                                  alarm when the mean of the last L residuals is beyond ε, exact for any
                                  residual, with bound, algorithm and --shard as for the threshold test
  [[components]] name             one of q (per-step failure probability), mttf_hours (q = 1 - exp(-dt/MTTF))
                                  or pmf = [P(τ=1), P(τ=2), …]; bias = [...] or ramp = [...] on the fault inputs;
                                  optional intermittent = { p_off, p_on }: the fault is present at the failure
                                  step, then switches off and back on with these per-step probabilities
                                  (threshold tests only; see examples/intermittent.toml)
  activity_window = 12            with intermittent components: the steps whose on/off activity is enumerated;
                                  the older activity is bounded (P^FN, P^TP midpoints of rigorous bounds)
  [model] kind = \"plant-filter\"   plant (inputs [u, v, f]) and filter (inputs [u, y]), each {a, b, c, d, dt};
                                  known, noise, fault (input counts), x0, optional known_input; optional
                                  [[model.segments]] from = k, plant, filter: another plant and filter from
                                  step k on (a time-varying model, analysed by superposition)
          kind = \"lti\"            system {a, b, c, d, dt} with known, noise, fault = [start, end), x0
                                  every system: optional e (rows): the descriptor system E x⁺ = A x + B u of FDITOOLS or
                                  FaultDetectionTools.jl, E invertible or singular of index one (docs/import.md)
          kind = \"pitot\"          the pitot-static probe of Wheeler et al. Sec. IV: washout, optional dt,
                                  airspeed, gamma_deg, h0, noise_variance, discretization";

/// `fdcert false-alarm worst-case --help`.
pub(super) const WORST_CASE: &str = "\
SPEC (TOML or JSON; start from examples/aileron.toml):
  title, threshold (T of |r_k| > T), frames (N)
  [system] a, b, c, d, dt         the interconnection M: first inputs and outputs are the uncertainty
                                  channels, other inputs unit white noise, the last output the residual
                                  optional e (rows): the descriptor system E x⁺ = A x + B u of FDITOOLS or
                                  FaultDetectionTools.jl, E invertible or singular of index one (docs/import.md)
  [uncertainty] ranges            [lower, upper] per real parameter
  [analysis]                      optional: grid_points (101), refine (true), envelope_tol (1e-6)";

/// `fdcert parity … --help`.
pub(super) const PARITY: &str = "\
SPEC (TOML or JSON; start from examples/f100_design.toml, examples/parity_user_model.toml or
  examples/parity_frequency.toml):
  title                           optional
  [model] kind = \"f100\"           or kind = \"lti\" with system {a, b, c, d, dt} and optional uncertainty
                                  (element standard deviations {a, b, c, d})
  [ensemble] kind = \"perturbed\"   size, seed, true_model; or \"nominal\"; or \"given\" with models, weights
  [noise] q, r                    diagonals of the control and sensor noise covariances
  [design]                        max_order, all_orders, checks, gram (\"null-space\" or \"acf\"),
                                  method (\"robust-detection\", \"robust-residual\", \"minimum-entropy\" or
                                  \"frequency-sampled\" with optional points, N >= p + 1), bias_sizes,
                                  optional weighting {a, b, c, d}: W(z) on the outputs (design only; gram = \"acf\",
                                  robust-residual or frequency-sampled)
  [[checks]]                      evaluate only, optional: order, coefficients over [y(k−p)…y(k), u(k−p)…u(k)]";

/// `fdcert kf evaluate --help`.
pub(super) const KF: &str = "\
SPEC (TOML or JSON; start from examples/f100_kf.toml):
  title                           optional
  [model] kind, [ensemble] kind, size, seed (optional skip_unstable), [noise] q, r   as a parity spec
  bias_sizes
  [filter] gain (rows)            or process_inputs (columns of B) with process_variances: a Riccati design
  [base_points]                   optional: percent, seed, equations (\"main-body\" or \"kfres\"), x, u, y
  wssr_window = 3                 optional: N of the WSSR statistic whose distinguishability table follows
                                  the residuals' (Sec. 5.2.4)";

/// `fdcert simulate --help`.
pub(super) const SIMULATE: &str = "\
SPEC (TOML or JSON; start from examples/f100_simulate.toml):
  title, duration, seed, [model] (as a parity spec), [truth] perturbed, seed
  [input] kind = \"white\"          or \"markov\" with variances, tau
  sensor_noise, [[failures]] time, sensor (from 1), size
  [[checks]] order, coefficients  optional kalman_gain
  [logic]                         optional: tau, wssr_threshold, sprt_threshold or sprt_error, bias_sizes,
                                  covariance or design_ensemble with noise, diagonal_isolation,
                                  sprt_lookback (the SPRTs start this many samples before the trigger; 0)
  [accommodation]                 optional, needs [logic]: blend (K of eq. (B-4), in [0, 1]) and relations =
                                  { kind = \"checks\", checks = [..] } (1-based, one per sensor; check j for sensor j),
                                  { kind = \"miso-arma\", order, design_ensemble } (Table 5-8), or
                                  { kind = \"ar-predictor\", order, design_ensemble } (eq. (B-9); no controls)";

/// `fdcert import --help`.
pub(super) const IMPORT: &str = "\
FILE (JSON or TOML; docs/import.md has the Julia and MATLAB scripts that write it):
  a, e (optional: a descriptor system, E singular of index one or invertible), b, c (one row: the residual), d, dt
  controls, disturbances, faults, noise, aux   the input groups: 1-based columns of b and d, each column in one group
--for certify   prints [residual]: the noise columns, then fault K (--fault K); controls, disturbances and aux
                must not reach the residual (checked on D, CB, ..., CA^(n-1)B, relative 1e-9)
--for analyze   prints [model] (kind = \"lti\": known = controls, noise, the faults or fault K) and [model.system];
                disturbances and aux must not reach the residual
Example:
  fdcert import filter.json --for certify --fault 1 > residual.toml";
