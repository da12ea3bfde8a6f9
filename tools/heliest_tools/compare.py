"""heliest's estimate against a reference (the autopilot's own estimate, or ground truth): the
agreement statistics of docs/real-data.md. Pure functions on arrays, tested in
tests/realdata/test_compare.py against hand-made rotations."""
import math

import numpy as np


def rotation_zyx(roll, pitch, yaw):
    """Body-to-NED rotation matrices (N x 3 x 3) of Euler angles, heliest's convention
    (docs/conventions.md): Rz(yaw) Ry(pitch) Rx(roll)."""
    roll, pitch, yaw = (np.asarray(a, dtype=float) for a in (roll, pitch, yaw))
    cr, sr, cp, sp, cy, sy = np.cos(roll), np.sin(roll), np.cos(pitch), np.sin(pitch), np.cos(yaw), np.sin(yaw)
    r = np.empty(roll.shape + (3, 3))
    r[..., 0, 0] = cy * cp
    r[..., 0, 1] = cy * sp * sr - sy * cr
    r[..., 0, 2] = cy * sp * cr + sy * sr
    r[..., 1, 0] = sy * cp
    r[..., 1, 1] = sy * sp * sr + cy * cr
    r[..., 1, 2] = sy * sp * cr - cy * sr
    r[..., 2, 0] = -sp
    r[..., 2, 1] = cp * sr
    r[..., 2, 2] = cp * cr
    return r


def rotation_angle(r_a, r_b):
    """The angle (rad) of the rotation between two attitudes, R_a^T R_b, per row: the attitude error
    whatever the parametrisation (no Euler singularity)."""
    m = np.einsum("nji,njk->nik", r_a, r_b)
    c = np.clip((np.trace(m, axis1=1, axis2=2) - 1.0) / 2.0, -1.0, 1.0)
    # acos loses precision near 0: the antisymmetric part's norm gives sin, atan2 both.
    s = 0.5 * np.sqrt((m[:, 2, 1] - m[:, 1, 2]) ** 2 + (m[:, 0, 2] - m[:, 2, 0]) ** 2 + (m[:, 1, 0] - m[:, 0, 1]) ** 2)
    return np.arctan2(s, c)


def tilt_angle(r_a, r_b):
    """The angle (rad) between the two attitudes' down axes in body axes: the tilt error alone,
    blind to heading (what roll and pitch agreement means without their yaw coupling)."""
    da = r_a[:, 2, :]  # third row of body-to-NED: NED down in body axes
    db = r_b[:, 2, :]
    c = np.clip(np.sum(da * db, axis=1), -1.0, 1.0)
    s = np.linalg.norm(np.cross(da, db), axis=1)
    return np.arctan2(s, c)


def heading_difference(yaw_a, yaw_b):
    """yaw_a - yaw_b wrapped to [-pi, pi)."""
    d = np.asarray(yaw_a, dtype=float) - np.asarray(yaw_b, dtype=float)
    return (d + math.pi) % (2 * math.pi) - math.pi


def match_times(t_est, t_ref, max_gap):
    """For each estimate time, the index of the nearest reference time, or -1 when the nearest is
    further than max_gap (same units). Both arrays ascending."""
    t_est = np.asarray(t_est)
    t_ref = np.asarray(t_ref)
    if len(t_ref) == 0:
        return np.full(len(t_est), -1, dtype=int)
    j = np.searchsorted(t_ref, t_est)
    j0 = np.clip(j - 1, 0, len(t_ref) - 1)
    j1 = np.clip(j, 0, len(t_ref) - 1)
    pick = np.where(np.abs(t_ref[j0] - t_est) <= np.abs(t_ref[j1] - t_est), j0, j1)
    return np.where(np.abs(t_ref[pick] - t_est) <= max_gap, pick, -1)


def stats(x):
    """RMS, 95th percentile and maximum of |x| (NaN for an empty series)."""
    x = np.abs(np.asarray(x, dtype=float))
    x = x[np.isfinite(x)]
    if len(x) == 0:
        return {"n": 0, "rms": float("nan"), "p95": float("nan"), "max": float("nan")}
    return {"n": int(len(x)), "rms": float(np.sqrt(np.mean(x * x))), "p95": float(np.percentile(x, 95)),
            "max": float(np.max(x))}
