# A flapping-frequency reading of the stroboscope.

std_msgs/Header header    # stamp: time of the reading
float64 frequency         # f, Hz: flapping frequency read off the stroboscope
float64 resolution        # Hz: resolution of the reading (the display's step)
