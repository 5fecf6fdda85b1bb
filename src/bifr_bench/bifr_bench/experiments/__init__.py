"""Experiments: the paper's test series run on the bench, and their results read from bags."""
