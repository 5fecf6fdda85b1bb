# The estimator's vibration-velocity stream: a batch of estimated samples.
#
# Sample k is taken at header.stamp + time_offset[k]. Every array has the same length.
# Sign: Delta v > 0 when the pendulum angle gamma increases (the robot moves in the
# direction of its thrust).

std_msgs/Header header        # stamp: time of the first sample of the batch
float64[] time_offset         # s: sample time minus header.stamp
float64[] pendulum_angle      # gamma, rad: filtered pendulum angle
float64[] delta_v             # Delta v = l * d(gamma)/dt, m/s
float64 latency               # s: group delay of the differentiator (already compensated in the stamps)
