"""Axes, units and attitude conventions: every conversion the importers make, in one place.

heliest's conventions (docs/conventions.md): body front-right-down (FRD), world north-east-down
(NED), quaternions Hamilton (w, x, y, z) rotating body vectors into NED. PX4 uses the same axes;
ROS (REP 103) uses body forward-left-up (FLU) and world east-north-up (ENU)."""
import numpy as np

GAUSS_PER_TESLA = 1.0e4


# --- PX4 units -------------------------------------------------------------------------------
def px4_integral_dt_s(values):
    """sensor_combined's gyro/accelerometer_integral_dt: seconds (float) in old PX4 logs,
    microseconds (unsigned integer) in newer ones."""
    v = np.asarray(values)
    if np.issubdtype(v.dtype, np.floating):
        return v.astype(float)
    return v.astype(float) * 1e-6


def px4_gps_position(data):
    """(lat_deg, lon_deg, alt_ellipsoid_m, alt_msl_m) from a vehicle_gps_position / sensor_gps
    record: lat/lon in 1e-7 deg and altitudes in mm in older PX4, degrees and metres in newer."""
    if "latitude_deg" in data:
        lat, lon = data["latitude_deg"].astype(float), data["longitude_deg"].astype(float)
        alt_e = data["altitude_ellipsoid_m"].astype(float)
        alt_msl = data["altitude_msl_m"].astype(float)
    else:
        lat, lon = data["lat"].astype(float) * 1e-7, data["lon"].astype(float) * 1e-7
        alt_msl = data["alt"].astype(float) * 1e-3
        alt_e = data["alt_ellipsoid"].astype(float) * 1e-3 if "alt_ellipsoid" in data else alt_msl
    return lat, lon, alt_e, alt_msl


# PX4's fix_type (0-1 none, 2 2D, 3 3D, 4 DGPS/SBAS, 5 RTK float, 6 RTK fixed, 8 extrapolated) to
# the sensor CSV's fix_quality (NMEA GGA: 0 none, 1 GPS, 2 DGPS, 4 RTK fixed, 5 RTK float). An
# extrapolated (dead-reckoned) fix is not a measurement: no fix.
_PX4_FIX = {0: 0, 1: 0, 2: 1, 3: 1, 4: 2, 5: 5, 6: 4, 8: 0}


def px4_fix_quality(fix_type):
    return np.array([_PX4_FIX.get(int(f), 0) for f in fix_type], dtype=int)


# --- ROS axes and units ----------------------------------------------------------------------
def flu_to_frd(v):
    """Body forward-left-up to forward-right-down (a rotation of pi about x): (x, -y, -z)."""
    v = np.asarray(v, dtype=float)
    return np.stack([v[..., 0], -v[..., 1], -v[..., 2]], axis=-1)


def enu_to_ned(v):
    """World east-north-up to north-east-down: (y, x, -z)."""
    v = np.asarray(v, dtype=float)
    return np.stack([v[..., 1], v[..., 0], -v[..., 2]], axis=-1)


def enu_cov_to_ned_diag(cov):
    """Diagonal (north, east, down) variances of a row-major 3x3 ENU covariance (9 values)."""
    c = np.asarray(cov, dtype=float).reshape(-1, 9)
    return np.stack([c[:, 4], c[:, 0], c[:, 8]], axis=-1)


# --- quaternions (Hamilton, w x y z) ---------------------------------------------------------
def quat_mul(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    aw, ax, ay, az = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    bw, bx, by, bz = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack([aw * bw - ax * bx - ay * by - az * bz,
                     aw * bx + ax * bw + ay * bz - az * by,
                     aw * by - ax * bz + ay * bw + az * bx,
                     aw * bz + ax * by - ay * bx + az * bw], axis=-1)


def quat_rotate(q, v):
    """R(q) v for Hamilton q (body to world)."""
    q = np.asarray(q, dtype=float)
    v = np.asarray(v, dtype=float)
    p = np.concatenate([np.zeros(v.shape[:-1] + (1,)), v], axis=-1)
    qc = q * np.array([1.0, -1.0, -1.0, -1.0])
    return quat_mul(quat_mul(q, p), qc)[..., 1:]


def quat_normalise(q):
    """Unit quaternions with w >= 0 (q and -q are the same rotation)."""
    q = np.asarray(q, dtype=float)
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.where(q[..., :1] < 0, -q, q)


# Rotation from ENU to NED (x_ned = R x_enu, R = [[0,1,0],[1,0,0],[0,0,-1]]): a rotation of pi
# about the axis (1, 1, 0)/sqrt(2).
Q_NED_FROM_ENU = np.array([0.0, np.sqrt(0.5), np.sqrt(0.5), 0.0])
# Rotation from FRD to FLU (and back): pi about x.
Q_FLU_FROM_FRD = np.array([0.0, 1.0, 0.0, 0.0])


def ros_quat_to_ned_frd(q_enu_flu):
    """A ROS orientation (body FLU to world ENU, w x y z) as body FRD to world NED."""
    return quat_normalise(quat_mul(quat_mul(Q_NED_FROM_ENU, q_enu_flu), Q_FLU_FROM_FRD))


def euler_zyx(q):
    """(roll, pitch, yaw) in rad of body-to-NED quaternions (the z-y-x Euler angles)."""
    q = np.asarray(q, dtype=float)
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    roll = np.arctan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = np.arcsin(np.clip(2 * (w * y - z * x), -1.0, 1.0))
    yaw = np.arctan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


# --- geodesy (WGS-84) ------------------------------------------------------------------------
_A = 6378137.0
_F = 1.0 / 298.257223563
_E2 = _F * (2 - _F)


def geodetic_to_ecef(lat_deg, lon_deg, h):
    lat, lon = np.radians(lat_deg), np.radians(lon_deg)
    n = _A / np.sqrt(1 - _E2 * np.sin(lat) ** 2)
    return np.stack([(n + h) * np.cos(lat) * np.cos(lon), (n + h) * np.cos(lat) * np.sin(lon),
                     (n * (1 - _E2) + h) * np.sin(lat)], axis=-1)


def geodetic_to_ned(lat_deg, lon_deg, h, origin):
    """NED position (m) of geodetic points about origin = (lat_deg, lon_deg, h)."""
    lat0, lon0 = np.radians(origin[0]), np.radians(origin[1])
    d = geodetic_to_ecef(lat_deg, lon_deg, h) - geodetic_to_ecef(*origin)
    sl, cl, so, co = np.sin(lat0), np.cos(lat0), np.sin(lon0), np.cos(lon0)
    r = np.array([[-sl * co, -sl * so, cl], [-so, co, 0.0], [-cl * co, -cl * so, -sl]])
    return d @ r.T
