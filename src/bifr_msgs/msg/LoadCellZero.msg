# A zero of the load cell read with the motor off: a tare, or the check after a run.

std_msgs/Header header                    # stamp: middle of the window of readings at rest
float64 zero                              # N: mean raw reading over the window (the cell's zero then)
float64 zero_standard_uncertainty         # N: standard uncertainty of that mean (batch means)
float64 published_zero                    # N: zero subtracted from the published readings after this event
float64 residual                          # N: zero - published_zero: mean of the readings as published after this event
float64 window                            # s: length of the window
uint32 sample_count                       # readings averaged
bool applied                              # true: a tare (the zero became published_zero); false: a check only
