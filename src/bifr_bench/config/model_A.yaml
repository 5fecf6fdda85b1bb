# bifr bench configuration — Model A: an overlay of bifr_model's default configuration of
# Model A (bifr_model/config/model_a.yaml: robot, bench, aerodynamics), merged over it
# key by key, with what only the bench needs: the standard uncertainties of the measured
# constants (read by the estimator), the virtual bench's simulation settings (bench_sim) and
# the sensor nodes' settings (their parameter defaults; -p name:=value on the command line
# overrides them). A robot, bench or aerodynamics key written here replaces bifr_model's
# (e.g. `bench: {mount: rigid}`); every other value of the model is bifr_model's, once.
#
# SI units; degrees only in keys ending _deg. "ASSUMPTION" marks every value the paper does
# not give: plausible for a ~5 g tethered (battery-less) crank-rocker flapping robot of this
# class, to be replaced by measured values.
model: A
uncertainty:                    # standard uncertainties u (k = 1) of the measured constants
                                # (the estimator's budget, docs/estimator.md); replace with the lab's
  robot_mass: 1.0e-5            # u(m) [kg]: lab balance, 0.01 g  ASSUMPTION
  rod_mass: 1.0e-5              # u(m_r) [kg]: lab balance, 0.01 g  ASSUMPTION
  rod_length: 5.0e-4            # u(l) [m]: ruler ±1 mm, rectangular → 0.58 mm ≈ 0.5 mm  ASSUMPTION
  gravity: 0.005                # u(g) [m/s²]: local g not measured (9.78–9.83 on Earth)  ASSUMPTION
  pendulum_zero: 5.0e-4         # u of the encoder zero against the horizon (markers 5 & 6) [rad]  ASSUMPTION
  air_density: 0.012            # u(ρ) [kg/m³]: 1 %, the day's temperature and pressure  ASSUMPTION
  wing_length: 5.0e-4           # u(R) [m]  ASSUMPTION
  wing_area: 1.8e-4              # u(S) [m²]: 2 %, area from a photograph  ASSUMPTION
  flapping_amplitude_deg: 0.5   # u(φ₀) [deg]: from the markers 3 & 4  ASSUMPTION
  load_cell_drift: 2.0e-6       # u of the drift rate while no zero after the run is read [N/s]  ASSUMPTION
  delta_v_gain: 0.005           # relative u of the encoder's Δv = l·γ̇ (rigid mount): differentiator pass band at 2f, 4f [1]  ASSUMPTION
  delta_v_marker_gain: 0.015    # relative u of the markers' Δv (compliant mount): harmonics ≥ 4 the fit leaves out (< 1.5 % of Δv's RMS), tracker scale 0.1 mm over 0.25 m (4e-4) [1]  ASSUMPTION
  mount_stiffness: 0.21          # u(k) [N/m]: 5 % of k: wire Ø ±1 % (k ∝ d⁴: 4 %), free length ±0.5 mm (1 %), E ±2 %  ASSUMPTION
simulation:                     # bench_sim
  state_rate: 1000.0            # ground-truth samples [Hz]
  batch_size: 10                # samples per BenchState message
  steps_per_sample: 1           # physics steps per ground-truth sample
  start_delay: 3.0              # robot at rest before the motor starts [s] (the load cell tares)
sensors:
  load_cell:
    rate: 1000.0                    # DAQ rate [Hz]
    mount_natural_frequency: 250.0  # aluminium block + cell [Hz]  ASSUMPTION
    mount_damping_ratio: 0.05       # ASSUMPTION
    filter_cutoff: 100.0            # analog low-pass before the DAQ [Hz]  ASSUMPTION
    noise: 5.0e-4                   # [N] ASSUMPTION
    offset: 0.05                    # zero before tare [N] ASSUMPTION
    drift: 2.0e-6                   # [N/s] ASSUMPTION
    tare_window: 1.0                # [s]
  pendulum:
    rate: 1000.0                    # [Hz]
    counts_per_revolution: 65536    # 16-bit absolute encoder  ASSUMPTION
  mocap:
    rate: 200.0                     # [Hz]
    noise: 1.0e-4                   # 0.1 mm (paper)
    dropout_rate: 0.0               # occlusions per second per marker
    dropout_duration: 0.05          # [s]
    rod_marker_distances: [0.05, 0.30]           # markers 1, 2 from the hinge [m]
    wing_root_offset: 0.01                       # [m]
    wing_marker_distances: [0.01, 0.08]          # markers 3, 4 from the wing root [m]
    horizon_markers: [-0.10, 0.05, -0.55, 0.10, 0.05, -0.55]   # markers 5, 6 in the bench frame [m]
    tracker_rpy_deg: [3.0, -4.5, 34.0]           # tracker pose  ASSUMPTION
    tracker_offset: [1.2, -0.4, 0.9]             # [m] ASSUMPTION
  stroboscope:
    rate: 2.0                       # [Hz]
    resolution: 0.01                # [Hz]
