"""The motion-capture tracker: six active markers seen in the tracker's own frame.

Geometry (docs/interfaces.md): in the bench frame B (origin at the hinge, x̂ horizontal
towards where the robot rises, ẑ up, ŷ = ẑ × x̂) the rod points along
d̂(γ) = (sin γ, 0, −cos γ), the swing's tangent is t̂ = (cos γ, 0, sin γ). The robot sits at
P = l·d̂ + q·t̂, q the deflection of a compliant mount (docs/bench.md; 0 on the rigid mount).
Markers 1 and 2 sit on the robot's side of the mount, on its line along the rod, at
s₁·d̂ + q·t̂ and s₂·d̂ + q·t̂: they move with the robot (ASSUMPTION: the parallelogram
flexure translates the robot without turning it, so the part that carries it stays
parallel to the rod); markers 3 and 4 on the tracked wing's leading edge
ê(φ) = cos φ·ŷ − sin φ·d̂, from its root at P + w·ŷ; markers 5 and 6 are fixed to the
stand, 5 → 6 along +x̂. The tracker sees p_T = R·p_B + o.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from bifr_bench.estimation import markers
from bifr_bench.parameters import ParameterForm, check_fields, out_of_range, setting

MARKER_IDS = np.array(markers.MARKER_IDS)


def rotation_from_rpy(roll: float, pitch: float, yaw: float) -> np.ndarray:
    """Rotation matrix R = Rz(yaw)·Ry(pitch)·Rx(roll), angles in rad, shape (3, 3)."""
    cr, sr, cp, sp, cy, sy = (np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch),
                              np.cos(yaw), np.sin(yaw))
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _flat_points(points: tuple[tuple[float, float, float], ...]) -> list[float]:
    """Points (x, y, z) as one list x1 y1 z1 x2 y2 z2 ... (the parameter's form)."""
    return [c for p in points for c in p]


def _points(flat: list[float]) -> tuple[tuple[float, float, float], ...]:
    return tuple(map(tuple, np.reshape(flat, (-1, 3))))


def _degrees(angles: tuple[float, ...]) -> list[float]:
    return [float(np.rad2deg(a)) for a in angles]


def _radians(degrees: list[float]) -> tuple[float, ...]:
    return tuple(np.deg2rad(degrees))


@dataclass(frozen=True)
class MocapSettings:
    """Where the markers are and how the tracker sees them.

    The mocap node's parameters are made from the fields' metadata
    (:func:`bifr_bench.parameters.setting`; ``horizon_markers`` flattened, ``tracker_rpy``
    in degrees as ``tracker_rpy_deg``).

    Attributes:
        rate: frame rate, Hz.
        noise: standard deviation of each coordinate, m.
        dropout_rate: occlusions per second per marker (0: none).
        dropout_duration: length of one occlusion, s.
        rod_marker_distances: (s₁, s₂), m from the hinge along the rod, s₁ < s₂ (on the
            robot's side of the mount: they move with its deflection q).
        wing_root_offset: w, m: the wing root's lateral offset from the rod's end.
        wing_marker_distances: (ρ₃, ρ₄), m from the wing root along the leading edge.
        horizon_markers: positions of markers 5 and 6 in the bench frame, m, shape (2, 3).
        tracker_rpy: roll, pitch, yaw of the bench frame in the tracker frame, rad.
        tracker_offset: o, m: the hinge's position in the tracker frame.
    """

    rate: float = setting(200.0, 'frame rate', 'Hz', minimum=1.0, maximum=2000.0)
    noise: float = setting(1e-4, 'standard deviation of each coordinate', 'm', minimum=0.0,
                           maximum=0.01)
    dropout_rate: float = setting(0.0, 'occlusions per second per marker', minimum=0.0,
                                  maximum=100.0)
    dropout_duration: float = setting(0.05, 'length of an occlusion', 's', minimum=1e-3,
                                      maximum=10.0)
    rod_marker_distances: tuple[float, float] = setting(
        (0.05, 0.25), 'distances of markers 1 and 2 from the hinge along the rod, m (s1 < s2)',
        minimum=0.0, maximum=10.0, length=2)
    wing_root_offset: float = setting(0.01, 'lateral offset of the wing root from the rod '
                                      'end', 'm', minimum=-1.0, maximum=1.0)
    wing_marker_distances: tuple[float, float] = setting(
        (0.01, 0.06), 'distances of markers 3 and 4 from the wing root along the leading '
        'edge, m (r3 < r4)', minimum=0.0, maximum=2.0, length=2)
    horizon_markers: tuple[tuple[float, float, float], ...] = setting(
        ((-0.10, 0.05, -0.40), (0.10, 0.05, -0.40)),
        'bench-frame positions of markers 5 and 6, x5 y5 z5 x6 y6 z6', 'm', minimum=-10.0,
        maximum=10.0, length=6, form=ParameterForm('horizon_markers', _flat_points, _points))
    tracker_rpy: tuple[float, float, float] = setting(
        (0.05, -0.08, 0.6), 'roll, pitch, yaw of the bench frame in the tracker frame',
        'degrees', minimum=-360.0, maximum=360.0, length=3,
        form=ParameterForm('tracker_rpy_deg', _degrees, _radians))
    tracker_offset: tuple[float, float, float] = setting(
        (1.2, -0.4, 0.9), 'position of the hinge in the tracker frame', 'm', minimum=-100.0,
        maximum=100.0, length=3)

    def __post_init__(self) -> None:
        if np.shape(self.horizon_markers) != (2, 3):
            raise ValueError('mocap horizon_markers must be two points (x, y, z)')
        # Each field's own range: its metadata, one source with the node's parameters.
        check_fields(self, out_of_range('mocap'))
        s1, s2 = self.rod_marker_distances
        if not 0 <= s1 < s2:
            raise ValueError(f'mocap rod_marker_distances must satisfy 0 <= s1 < s2, got '
                             f'{self.rod_marker_distances!r}')
        r3, r4 = self.wing_marker_distances
        if not 0 <= r3 < r4:
            raise ValueError(f'mocap wing_marker_distances must satisfy 0 <= r3 < r4, got '
                             f'{self.wing_marker_distances!r}')


def marker_positions_bench(rod_length: float, pendulum_angle: np.ndarray,
                           flapping_angle: np.ndarray, settings: MocapSettings,
                           mount_deflection: np.ndarray | None = None) -> np.ndarray:
    """Exact marker positions in the bench frame, m, shape (n, 6, 3).

    Args:
        rod_length: l, m.
        pendulum_angle: γ, rad, shape (n,).
        flapping_angle: φ, rad, shape (n,).
        settings: marker placement.
        mount_deflection: q, m, shape (n,): the robot's deflection along t̂ (None: a rigid
            mount, q ≡ 0).
    """
    gamma = np.asarray(pendulum_angle, dtype=float)
    phi = np.asarray(flapping_angle, dtype=float)
    n = len(gamma)
    rod = np.stack([np.sin(gamma), np.zeros(n), -np.cos(gamma)], axis=-1)
    lateral = np.array([0.0, 1.0, 0.0])
    edge = np.cos(phi)[:, None] * lateral - np.sin(phi)[:, None] * rod
    root = rod_length * rod + settings.wing_root_offset * lateral
    s1, s2 = settings.rod_marker_distances
    r3, r4 = settings.wing_marker_distances
    positions = np.empty((n, 6, 3))
    positions[:, 0] = s1 * rod
    positions[:, 1] = s2 * rod
    if mount_deflection is not None:
        # The robot and the part that carries markers 1 & 2 are displaced by q·t̂.
        q = np.asarray(mount_deflection, dtype=float)[:, None]
        tangent = np.stack([np.cos(gamma), np.zeros(n), np.sin(gamma)], axis=-1)
        positions[:, 0] += q * tangent
        positions[:, 1] += q * tangent
        root = root + q * tangent
    positions[:, 2] = root + r3 * edge
    positions[:, 3] = root + r4 * edge
    positions[:, 4:] = np.asarray(settings.horizon_markers)
    return positions


@dataclass
class MocapModel:
    """Frames as the tracker delivers them: rotated, offset, noisy, sometimes occluded.

    Args:
        settings: marker placement and tracker properties.
        rod_length: l, m.
        seed: seed of noise and occlusions.
    """

    settings: MocapSettings
    rod_length: float
    seed: int = 0
    _rng: np.random.Generator = field(init=False, repr=False)
    _occluded_until: np.ndarray = field(init=False, repr=False)

    def __post_init__(self) -> None:
        self._rng = np.random.default_rng(self.seed)
        self._occluded_until = np.full(6, -np.inf)
        self.rotation = rotation_from_rpy(*self.settings.tracker_rpy)
        self.offset = np.asarray(self.settings.tracker_offset, dtype=float)

    def frames(self, times: np.ndarray, pendulum_angle: np.ndarray,
               flapping_angle: np.ndarray, mount_deflection: np.ndarray | None = None
               ) -> tuple[np.ndarray, np.ndarray]:
        """Return (positions (n, 6, 3) in the tracker frame, m; visible (n, 6) bool).

        ``times``: t (s), ``pendulum_angle``: γ (rad), ``flapping_angle``: φ (rad),
        ``mount_deflection``: q (m; None: rigid mount), each shape (n,). Occluded markers have
        NaN positions.
        """
        times = np.asarray(times, dtype=float)
        positions = marker_positions_bench(self.rod_length, pendulum_angle, flapping_angle,
                                           self.settings, mount_deflection
                                           ) @ self.rotation.T + self.offset
        if self.settings.noise > 0:
            positions += self._rng.normal(0.0, self.settings.noise, positions.shape)
        visible = np.ones((len(times), 6), dtype=bool)
        if self.settings.dropout_rate > 0:
            period = 1.0 / self.settings.rate
            for k, t in enumerate(times):
                starts = self._rng.random(6) < self.settings.dropout_rate * period
                self._occluded_until[starts] = np.maximum(
                    self._occluded_until[starts], t + self.settings.dropout_duration)
                visible[k] = t >= self._occluded_until
        positions[~visible] = np.nan
        return positions, visible
