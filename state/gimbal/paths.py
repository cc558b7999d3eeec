"""The smooth rotations the lab plots the angles along: a slerp between two orientations or a
steady spin about a fixed axis (``GimbalSettings.path``), sampled once per path and sequence."""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from state.gimbal.document import GimbalSettings
from transforms import euler, gimbal
from transforms import quaternion as Q

SAMPLES = 361


@dataclass(frozen=True)
class PathData:
    t: np.ndarray  # (n,) 0..1
    quaternions: np.ndarray  # (n, 4) w, x, y, z: continuous along the path
    angles: np.ndarray  # (n, 3) the written angles (radians), principal values: they jump
    locked: np.ndarray  # (n,) the extraction hit lock exactly
    jumps: np.ndarray  # (n - 1, 3) where each angle's curve breaks
    lock_distance: np.ndarray  # (n,) radians of the middle angle from lock


def _zyx(deg) -> np.ndarray:
    return Q.from_matrix(euler.euler_to_matrix("ZYX", np.radians(deg)))


def path_quaternions(settings: GimbalSettings, n: int = SAMPLES) -> np.ndarray:
    start = _zyx(settings.path_start)
    if settings.path == "spin":
        return gimbal.spin_path(start, settings.spin_axis, 2.0 * math.pi, n)
    return gimbal.slerp_path(start, _zyx(settings.path_end), n)


@functools.lru_cache(maxsize=8)
def _path(path, start, end, axis, n) -> np.ndarray:
    # The same rotation whatever the sequence: sampled once, read once per sequence.
    s = GimbalSettings(path=path, path_start=start, path_end=end, spin_axis=axis)
    qs = path_quaternions(s, n)
    qs.flags.writeable = False
    return qs


@functools.lru_cache(maxsize=32)
def _cached(seq, path, start, end, axis, n) -> PathData:
    qs = _path(path, start, end, axis, n)
    angles, locked = gimbal.angle_track(seq, qs)
    distance = gimbal.lock_distances(seq, angles)
    return PathData(np.linspace(0.0, 1.0, n), qs, angles, locked, gimbal.jumps(angles), distance)


def path_data(seq: str, settings: GimbalSettings, n: int = SAMPLES) -> PathData:
    return _cached(seq, settings.path, settings.path_start, settings.path_end,
                   settings.spin_axis, n)  # fmt: skip


def quaternion_at(settings: GimbalSettings, t: float) -> np.ndarray:
    """The orientation at ``t`` (0..1) along the path."""
    t = min(max(float(t), 0.0), 1.0)
    start = _zyx(settings.path_start)
    if settings.path == "spin":
        return Q.qmul(Q.from_axis_angle(settings.spin_axis, t * 2.0 * math.pi), start)
    return Q.slerp(start, _zyx(settings.path_end), t)


#: The airplane counts as on the path within this angle of its orientation at t (degrees).
ON_PATH_DEG = 0.01


def on_path(settings: GimbalSettings, t: float, q) -> bool:
    """Whether orientation ``q`` (w, x, y, z) is the path's at ``t``: only then do the plot's
    dots at t show the current angles."""
    return math.degrees(gimbal.geodesic_angle(quaternion_at(settings, t), q)) <= ON_PATH_DEG


def zyx_degrees(q) -> tuple[float, float, float]:
    """An orientation as the settings store a path's ends: E(ZYX, …) in degrees."""
    return tuple(float(v) for v in euler.matrix_to_euler("ZYX", Q.to_matrix(q)).degrees)
