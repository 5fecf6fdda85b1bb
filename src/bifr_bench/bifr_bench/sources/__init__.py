"""Readers of the lab's exported files, replayed by the sensor nodes' `csv` source."""
