# One flapping cycle as the estimator measured it, resampled on a fixed phase grid.
#
# Phase origin (the paper's): t/tau = 0 at the start of the down-stroke, at the maximum
# flapping angle. Every array has the same length as phase.

std_msgs/Header header        # stamp: start time of the cycle (t/tau = 0)
string setup                  # "fixed" | "oscillatory"
string robot_model            # "A" | "B"
uint32 cycle_index            # 0, 1, 2, ... counted from the estimator's start
bool steady                   # true once the bench has settled; only steady cycles enter the means
float64 period                # tau, s: duration of this cycle
float64 mean_pendulum_angle   # rad: mean gamma over the cycle (0 in the fixed test)
float64 mean_thrust           # N: mean load-cell thrust over the cycle (NaN in the oscillatory test)

float64[] phase               # t/tau, 1: the fixed grid, in [0, 1)
float64[] flapping_angle      # phi, rad
float64[] flapping_rate       # d(phi)/dt, rad/s
float64[] delta_v             # Delta v, m/s (zeros in the fixed test)
float64[] thrust              # N: load-cell thrust (fixed test; empty in the oscillatory test)
