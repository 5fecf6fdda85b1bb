# One active marker of the motion-capture tracker, in the tracker's own frame.
#
# Marker ids are fixed by the bench (see the README, "Motion capture"):
uint8 ROD_UPPER = 1       # on the pendulum rod, near the hinge
uint8 ROD_LOWER = 2       # on the pendulum rod, near the robot
uint8 WING_ROOT = 3       # on a wing's leading edge, near the root
uint8 WING_TIP = 4        # on the same leading edge, towards the tip
uint8 HORIZON_FIRST = 5   # fixed at the bottom of the rod: local horizon, first point
uint8 HORIZON_SECOND = 6  # fixed at the bottom of the rod: local horizon, second point

uint8 id                        # marker id, 1..6 (constants above)
geometry_msgs/Point position    # m, in the tracker frame (header.frame_id of the frame)
bool visible                    # false: occluded in this frame; position is then NaN
