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
