# Ground truth of the virtual bench: a batch of consecutive samples at a fixed period.
#
# Batched because the physics runs at kilohertz rates; sample k is taken at
# header.stamp + k * sample_period. Every array has the same length.

string SETUP_FIXED = "fixed"            # robot clamped to the load cell
string SETUP_OSCILLATORY = "oscillatory"  # robot at the end of the free pendulum

std_msgs/Header header        # stamp: time of the first sample of the batch (bench clock)
string setup                  # "fixed" | "oscillatory"
string robot_model            # "A" (two wings) | "B" (four wings, clap-and-peel)
float64 flapping_frequency    # f, Hz: the robot's current flapping frequency
float64 sample_period         # s: time between consecutive samples
float64 motor_time            # s: time since the motor started, at the first sample (< 0: at rest)

float64[] flapping_angle      # phi, rad: flapping angle of the wing carrying markers 3 & 4
float64[] flapping_rate       # d(phi)/dt, rad/s
float64[] pendulum_angle      # gamma, rad: rod angle from the vertical (0 in the fixed test)
float64[] pendulum_rate       # d(gamma)/dt, rad/s
float64[] delta_v             # Delta v, m/s: vibration velocity of the robot along its thrust axis
                              # (l * d(gamma)/dt on the rigid pendulum; with the compliant mount of
                              # docs/bench.md (l * d(gamma)/dt + dq/dt) * cos(beta), q the mount's deflection)
float64[] mount_deflection    # q, m: the robot's deflection along the swing's tangent from the rod's line
                              # through the hinge (0 on the rigid mount; docs/bench.md)
float64[] thrust              # T, N: instantaneous aerodynamic thrust of all wings
float64[] mount_force         # N: force the rigid mount transmits to the load cell (fixed test; 0 otherwise)
