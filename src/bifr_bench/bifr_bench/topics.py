"""The topic and service names of the node graph, each written here once.

They are a public interface (README.md's tables): users script against them. The
nodes' own names are relative, so that a namespace (a launch file's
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

#: Every topic above, in the order of README.md's table.
TOPICS = (BENCH_STATE, LOAD_CELL_WRENCH, PENDULUM_JOINT_STATES, MOCAP_MARKERS,
          STROBOSCOPE_FREQUENCY, ESTIMATOR_DELTA_V, ESTIMATOR_CYCLES, LOAD_CELL_ZERO,
          ESTIMATOR_MEAN_THRUST, MODEL_PREDICTION, CLOCK, DIAGNOSTICS)

BENCH_SIM_START_MOTOR = 'bench_sim/start_motor'
BENCH_SIM_STOP_MOTOR = 'bench_sim/stop_motor'
LOAD_CELL_TARE = 'load_cell/tare'
LOAD_CELL_READ_ZERO = 'load_cell/read_zero'
STROBOSCOPE_ENTER_READING = 'stroboscope/enter_reading'
#: Every service above.
SERVICES = (BENCH_SIM_START_MOTOR, BENCH_SIM_STOP_MOTOR, LOAD_CELL_TARE, LOAD_CELL_READ_ZERO,
            STROBOSCOPE_ENTER_READING)

#: The pendulum hinge's joint in ``pendulum/joint_states`` (sensor_msgs/JointState.name).
PENDULUM_JOINT = 'pendulum_hinge'


def absolute(topic: str, namespace: str = '') -> str:
    """The full name of ``topic`` in ``namespace`` (default the root): what a bag records."""
    if topic.startswith('/'):
        return topic
    space = namespace.strip('/')
    return f'/{space}/{topic}' if space else f'/{topic}'
