# One motion-capture frame: every marker of the bench seen at one capture instant.
#
# Markers keep their ids from frame to frame; an occluded marker stays in the list
# with visible = false, so that consumers can count dropouts per marker.

std_msgs/Header header    # stamp: capture time of the frame; frame_id: the tracker's frame
Marker[] markers          # the six markers, ordered by id
