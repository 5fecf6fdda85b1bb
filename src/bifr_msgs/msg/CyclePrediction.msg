# The aerodynamic model's prediction for one measured flapping cycle.
#
# C_T0: the quasi-steady model driven by the measured flapping angle, without vibration.
# C_Tv: the same model with the measured vibration velocity Delta v added.

std_msgs/Header header                          # stamp: start time of the cycle (as CycleKinematics)
string robot_model                              # "A" | "B"
uint32 cycle_index                              # cycle_index of the CycleKinematics it answers
float64 mean_thrust_coefficient_no_vibration    # mean C_T0 over the cycle, 1
float64 mean_thrust_coefficient_with_vibration  # mean C_Tv over the cycle, 1
float64 relative_change                         # (mean C_Tv - mean C_T0) / mean C_T0, 1

float64[] phase                                 # t/tau, 1: the grid of the profiles
float64[] thrust_coefficient_no_vibration       # C_T0(t/tau), 1
float64[] thrust_coefficient_with_vibration     # C_Tv(t/tau), 1
