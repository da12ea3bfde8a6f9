"""The IMU rows of a sensor CSV version 2 as uniformly sampled rate series (for heliest-allan):
gyro rate (rad/s) and specific force (m/s^2) per sample, the sample period, and the stretch used."""
import numpy as np

from .sensor_csv import FormatError, read_sensor_csv

G0 = 9.80665  # standard gravity, m/s^2 (heliest::g0)


class Series:
    def __init__(self, t_us, gyro, accel, period_s, note):
        self.t_us, self.gyro, self.accel, self.period_s, self.note = t_us, gyro, accel, period_s, note

    @property
    def seconds(self):
        return self.gyro.shape[0] * self.period_s


def load_imu(path):
    """(t_us, gyro n x 3, accel n x 3, period_s) from the imu (increments / dt) or imu_rate rows."""
    d = read_sensor_csv(path, ["imu", "imu_rate"])
    if d["imu"]["time_us"].size >= 2:
        r = d["imu"]
        dt = r["dt_s"]
        if np.any(~(dt > 0)):
            raise FormatError(f"{path}: an imu row with dt_s <= 0")
        gyro = np.stack([r[f"dtheta_{a}_rad"] / dt for a in "xyz"], axis=-1)
        accel = np.stack([r[f"dv_{a}_mps"] / dt for a in "xyz"], axis=-1)
        return r["time_us"], gyro, accel, float(np.median(dt)), "imu"
    if d["imu_rate"]["time_us"].size >= 2:
        r = d["imu_rate"]
        gyro = np.stack([r[f"gyro_{a}_radps"] for a in "xyz"], axis=-1)
        accel = np.stack([r[f"accel_{a}_mps2"] for a in "xyz"], axis=-1)
        return r["time_us"], gyro, accel, float(np.median(np.diff(r["time_us"]))) * 1e-6, "imu_rate"
    raise FormatError(f"{path}: fewer than two imu or imu_rate rows: no IMU record")


def contiguous_runs(t_us, period_s, factor=1.5):
    """(start, end) index ranges (end exclusive) without a missing sample between consecutive rows."""
    brk = np.nonzero(np.diff(t_us) > factor * period_s * 1e6)[0]
    starts = np.concatenate([[0], brk + 1])
    ends = np.concatenate([brk + 1, [t_us.size]])
    return list(zip(starts.tolist(), ends.tolist()))


def at_rest_mask(gyro, accel, period_s, window_s=1.0, gyro_std=0.02, accel_tol=0.3, accel_std=0.3):
    """Samples in windows of window_s whose gyro scatter is below gyro_std (rad/s), whose mean
    specific force has the norm of gravity within accel_tol (m/s^2) and scatters below accel_std."""
    n = gyro.shape[0]
    w = max(int(round(window_s / period_s)), 2)
    mask = np.zeros(n, dtype=bool)
    for s in range(0, n - w + 1, w):
        g, a = gyro[s:s + w], accel[s:s + w]
        if (np.max(np.std(g, axis=0)) < gyro_std and abs(np.linalg.norm(a.mean(axis=0)) - G0) < accel_tol
                and np.max(np.std(a, axis=0)) < accel_std):
            mask[s:s + w] = True
    return mask


def select(path, start_s=None, end_s=None, rest=False):
    """The longest stretch without missing samples (within [start_s, end_s] from the first row, and
    at rest if asked) as a Series."""
    t, gyro, accel, period, kind = load_imu(path)
    keep = np.ones(t.size, dtype=bool)
    rel = (t - t[0]) * 1e-6
    if start_s is not None:
        keep &= rel >= start_s
    if end_s is not None:
        keep &= rel <= end_s
    if rest:
        keep &= at_rest_mask(gyro, accel, period)
    best = (0, 0)
    for a, b in contiguous_runs(t, period):
        # split each run where keep is false
        idx = np.arange(a, b)
        k = keep[a:b]
        if not np.any(k):
            continue
        edges = np.diff(np.concatenate([[0], k.astype(int), [0]]))
        for s, e in zip(np.nonzero(edges == 1)[0], np.nonzero(edges == -1)[0]):
            if e - s > best[1] - best[0]:
                best = (idx[s], idx[e - 1] + 1)
    s, e = best
    if e - s < 100:
        raise FormatError(f"{path}: no stretch of 100 or more samples without a missing sample"
                          + (" at rest" if rest else ""))
    jitter = float(np.std(np.diff(t[s:e]))) * 1e-6 / period
    note = (f"{kind} rows {s}..{e - 1} ({(e - s) * period:.1f} s from {rel[s]:.1f} s, period {period * 1e3:.3f} ms, "
            f"time-stamp jitter {100 * jitter:.1f} % of it)")
    return Series(t[s:e], gyro[s:e], accel[s:e], period, note)
