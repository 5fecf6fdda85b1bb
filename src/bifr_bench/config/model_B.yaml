# bifr bench configuration — Model B: robot, bench, aerodynamics (read by bifr_model) and the
# settings of the virtual bench and the sensor nodes (read by bifr_bench's nodes as their
# parameter defaults; a -p name:=value on the command line overrides them).
#
# SI units; degrees only in keys ending _deg. Sections other than robot, bench and
# aerodynamics (e.g. sensors) may be added to this file; bifr_model ignores them.
# "ASSUMPTION" marks every value the paper does not give: plausible for a ~6 g
# tethered (battery-less) crank-rocker clap-and-peel robot of this class, to be replaced by measured values.
robot:
  model: B
  wing_count: 4                 # N (paper)
  wing_length: 0.14             # R [m]            ASSUMPTION
  wing_area: 0.0084             # S of one wing [m²]  ASSUMPTION (mean chord 60 mm)
  chord:
    shape: tabulated            # c(r): broad root, rounded tip  ASSUMPTION
    r_over_R:        [0.0, 0.25, 0.5, 0.75, 0.9, 1.0]
    chord_over_mean: [1.15, 1.15, 1.12, 1.0, 0.8, 0.5]
  flapping_amplitude_deg: 40.0  # φ₀; φ = (φ₀/2)(1 + p(2πft)) from the clap plane, Φ = φ₀
                                # (about half the stroke of Model A, paper)  ASSUMPTION
  flapping_profile:             # crank-rocker (paper); link ratios ASSUMPTION
    kind: crank_rocker
    crank: 1.0
    coupler: 4.0
    rocker: 2.5
    ground: 4.0
  mass: 0.006                   # m [kg], tethered on the bench  ASSUMPTION
  section_thickness: 0.0005     # a in m11 = ¼πρa² [m] (leading-edge spar)  ASSUMPTION
  wing_areal_density: 0.030     # σ [kg/m²] of the flat-plate wing  ASSUMPTION: 15 µm polyester
                                # film (1390 kg/m³: 0.021 kg/m²) plus carbon spars and ribs
                                # spread over the area (≈ 0.009 kg/m²); one wing σS = 0.25 g
bench:
  rod_length: 0.40              # l [m]            ASSUMPTION
  rod_mass: 0.022               # m_r [kg]  ASSUMPTION: beech dowel Ø10 mm × 0.40 m, 700 kg/m³:
                                # 700·π·0.005²·0.40 = 0.0220 kg
  hinge_damping: 0.002          # c [N·m·s/rad]    ASSUMPTION
  gravity: 9.81                 # g [m/s²]
  air_density: 1.2              # ρ [kg/m³] (sea level, 20 °C)
  flapping_frequency: 6.0       # f [Hz] (the paper's operating point)
  spin_up_time: 2.0             # motor ramp 0 → f [s]  ASSUMPTION
  # How the robot sits on the rod's end (bifr_model.mount, docs/bench.md). The compliant
  # preset: a parallelogram flexure of two parallel spring-steel wires continuing the rod: the
  # robot translates along the thrust axis without turning (as the model assumes).
  # bench.mount: rigid (or Bench(..., mount='rigid'), bench_sim -p mount:=rigid) is the rigid
  # pendulum of the first version.
  mount: spring
  mount_stiffness: 4.75         # k [N/m]  ASSUMPTION: two music wires Ø0.50 mm, E = 200 GPa,
                                # free length L = 145.8 mm, in guided bending: k = 2·12EI/L³,
                                # I = πd⁴/64, = 4.75 N/m. L is chosen to put the compliant mode at
                                # f_n = 6.01 Hz ≈ f (a bench built to study the effect; the design
                                # chart shows other choices). The wires' 0.45 g are neglected
                                # (13/35 of it moves with the robot: 0.17 g)
  mount_damping_ratio: 0.005    # ζ_m of the flexure and its clamps  ASSUMPTION (steel loss
                                # factor ~0.001–0.01, ζ ≈ loss factor/2)
  rod_youngs_modulus: 1.4e10    # E [Pa] of beech along the grain  ASSUMPTION (bench.mount: rod)
  rod_diameter: 0.010           # d [m] of the dowel  ASSUMPTION (bench.mount: rod)
  stroke_plane_angle_deg: 0.0   # β: thrust along the swing's tangent (the paper's photos)
aerodynamics:
  # Pitch η(r,t), see model_a.yaml. ASSUMPTION: ≈ 40° at the tip, b1 > 0, slightly advanced.
  pitch:
    A01: 0.0
    A02: 0.0
    A03: 0.0
    A11: 0.8
    A12: 0.0
    A13: 0.0
    A21: 0.0
    A22: 0.0
    A23: 0.0
    B11: 2.5
    B12: 17.8
    B13: 0.0
    B21: 0.0
    B22: 2.0
    B23: 0.0
  translational_coefficient: 1.2   # C_t  ASSUMPTION
  rotational_coefficient: 3.14     # C_R  ASSUMPTION (π)
  fling_coefficient: 2.0           # C_F  ASSUMPTION
  interaction: true                # clap-and-peel on (docs/model.md: η_fling, c_eff)
  interaction_angle_deg: 15.0      # φ_int: zone of interaction from the clap plane  ASSUMPTION
  peel_chord_fraction: 0.5         # κ: chord fraction on the partner wing at the clap  ASSUMPTION
  fling_transition_deg: 3.0        # δ: blend of the fling switch (0 = the paper's sharp switch)
  blade_elements: 50
uncertainty:                    # standard uncertainties u (k = 1) of the measured constants
                                # (the estimator's budget, docs/estimator.md); replace with the lab's
  robot_mass: 1.0e-5            # u(m) [kg]: lab balance, 0.01 g  ASSUMPTION
  rod_mass: 1.0e-5              # u(m_r) [kg]: lab balance, 0.01 g  ASSUMPTION
  rod_length: 5.0e-4            # u(l) [m]: ruler ±1 mm, rectangular → 0.58 mm ≈ 0.5 mm  ASSUMPTION
  gravity: 0.005                # u(g) [m/s²]: local g not measured (9.78–9.83 on Earth)  ASSUMPTION
  pendulum_zero: 5.0e-4         # u of the encoder zero against the horizon (markers 5 & 6) [rad]  ASSUMPTION
  air_density: 0.012            # u(ρ) [kg/m³]: 1 %, the day's temperature and pressure  ASSUMPTION
  wing_length: 5.0e-4           # u(R) [m]  ASSUMPTION
  wing_area: 1.7e-4              # u(S) [m²]: 2 %, area from a photograph  ASSUMPTION
  flapping_amplitude_deg: 0.5   # u(φ₀) [deg]: from the markers 3 & 4  ASSUMPTION
  load_cell_drift: 2.0e-6       # u of the drift rate while no zero after the run is read [N/s]  ASSUMPTION
  delta_v_gain: 0.005           # relative u of Δv's amplitude: differentiator pass band at 2f, 4f [1]  ASSUMPTION
  mount_stiffness: 0.24          # u(k) [N/m]: 5 % of k: wire Ø ±1 % (k ∝ d⁴: 4 %), free length ±0.5 mm (1 %), E ±2 %  ASSUMPTION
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
