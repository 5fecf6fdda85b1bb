# The estimator's running mean thrust and thrust coefficient over the steady cycles so far.

std_msgs/Header header                    # stamp: end time of the last cycle included
string setup                              # "fixed" | "oscillatory"
string robot_model                        # "A" | "B"
float64 flapping_frequency                # f, Hz: from the measured cycle periods
float64 stroboscope_frequency             # Hz: last stroboscope reading (NaN if none)
float64 thrust                            # mean thrust T, N
float64 thrust_standard_error             # N: standard error of T across cycles (NaN below 2 cycles)
float64 thrust_coefficient                # C_T = T / (1/2 rho (2 pi f R Phi)^2 S N), 1
float64 thrust_coefficient_standard_error # 1: standard error of C_T across cycles
uint32 cycle_count                        # number of steady cycles in the mean
uint32 last_cycle_index                   # cycle_index of the last cycle included
float64 mean_pendulum_angle               # gamma_0, rad: mean pendulum angle (0 in the fixed test)

# The uncertainty budget (GUM; standard uncertainties, k = 1; docs/estimator.md).
float64 thrust_uncertainty                # u_c(T), N: combined standard uncertainty of T
float64 thrust_statistical_uncertainty    # N: its statistical part (cycle to cycle, corrected for correlation)
float64 thrust_coefficient_uncertainty    # u_c(C_T), 1: T, f and the geometry (rho, R, Phi, S)
float64 thrust_coefficient_statistical_uncertainty  # 1: from the statistical parts of T and f
float64 flapping_frequency_uncertainty    # u(f), Hz (statistical: the cycle boundaries)
string[] budget_terms                     # names of the budget's terms of T
float64[] budget_values                   # N: each term's contribution |c_i| u(x_i)
uint32 first_cycle_index                  # cycle_index of the first cycle included
uint32 gap_restarts                       # times the mean restarted after a gap since the start (it never spans one)
# The load cell's zeros (fixed test; NaN when not read): the tare protocol.
float64 zero_before                       # N: residual of the zero read before the run (0 after a tare)
float64 zero_before_time                  # s: its time, relative to header.stamp (negative)
float64 zero_after                        # N: residual of the zero read after the motor stopped: the drift
float64 zero_after_time                   # s: its time, relative to header.stamp
float64 drift_rate                        # N/s: (zero_after - zero_before) / time between them
float64 drift_correction                  # N: subtracted from the mean force (the zero at the cycles' mean time)
bool drift_corrected                      # both zeros were read and the linear drift correction is applied
