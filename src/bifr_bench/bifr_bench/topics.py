"""The topic names of the node graph, each written here once.

They are a public interface (README.md's table of topics): users script against them. The
nodes' own topics are relative, so that a namespace (a launch file's
``<push-ros-namespace>``, ``__ns``) moves a whole bench; a bag recorded in the root namespace
holds them absolute (:func:`absolute`). ``/diagnostics`` and ``/clock`` are absolute by ROS's
conventions (the diagnostics aggregator and ``use_sim_time`` read them there).
"""

from __future__ import annotations

BENCH_STATE = 'bench/state'
LOAD_CELL_WRENCH = 'load_cell/wrench'
LOAD_CELL_ZERO = 'load_cell/zero'
PENDULUM_JOINT_STATES = 'pendulum/joint_states'
MOCAP_MARKERS = 'mocap/markers'
STROBOSCOPE_FREQUENCY = 'stroboscope/frequency'
ESTIMATOR_DELTA_V = 'estimator/delta_v'
ESTIMATOR_CYCLES = 'estimator/cycles'
ESTIMATOR_MEAN_THRUST = 'estimator/mean_thrust'
MODEL_PREDICTION = 'model/prediction'
DIAGNOSTICS = '/diagnostics'
CLOCK = '/clock'


def absolute(topic: str, namespace: str = '') -> str:
    """The full name of ``topic`` in ``namespace`` (default the root): what a bag records."""
    if topic.startswith('/'):
        return topic
    space = namespace.strip('/')
    return f'/{space}/{topic}' if space else f'/{topic}'
