"""The sensor CSV version 2 and the reference CSV version 1 (the formats agreed in issue 12; the C++
reader and writer are src/can/sensor_csv.*), written by the importers and read by heliest-allan and
heliest-magcal: this is the Python side."""
import csv
import math

import numpy as np

SENSOR_MAGIC = "# heliest-sensor-csv 2"
REFERENCE_MAGIC = "# heliest-reference-csv 1"

KIND_COLUMNS = {
    "imu": ["dt_s", "dtheta_x_rad", "dtheta_y_rad", "dtheta_z_rad", "dv_x_mps", "dv_y_mps", "dv_z_mps"],
    "imu_rate": ["gyro_x_radps", "gyro_y_radps", "gyro_z_radps", "accel_x_mps2", "accel_y_mps2", "accel_z_mps2"],
    "accelerometer": ["accel_x_mps2", "accel_y_mps2", "accel_z_mps2"],
    "magnetometer": ["mag_x_gauss", "mag_y_gauss", "mag_z_gauss"],
    "gps": ["lat_deg", "lon_deg", "alt_m", "h_acc_m", "v_acc_m", "vn_mps", "ve_mps", "vd_mps", "vel_acc_mps",
            "fix_quality", "satellites"],
    "compass": ["yaw_rad"],
    "inclinometers": ["roll_rad", "pitch_rad"],
}
# Columns a row of its kind may leave empty (unknown accuracy, no velocity).
OPTIONAL = {"h_acc_m", "v_acc_m", "vn_mps", "ve_mps", "vd_mps", "vel_acc_mps", "satellites"}
INTEGER = {"fix_quality", "satellites"}
REFERENCE_COLUMNS = ["time_us", "qw", "qx", "qy", "qz", "roll_rad", "pitch_rad", "yaw_rad",
                     "north_m", "east_m", "down_m", "vn_mps", "ve_mps", "vd_mps"]


class FormatError(Exception):
    """Bad input: the message names the file, line and column."""


def _fmt(x, integer=False):
    if x is None:
        return ""
    x = float(x)
    if not math.isfinite(x):
        return ""
    if integer:
        return str(int(round(x)))
    return "%.10g" % x


def _all_columns():
    cols = ["time_us", "kind"]
    for names in KIND_COLUMNS.values():
        for c in names:
            if c not in cols:
                cols.append(c)
    return cols


def write_sensor_csv(path, blocks, comments=(), origin=None):
    """blocks: list of (kind, time_us int array, {column: array}) ; rows written time-ordered
    (a stable merge, so each kind keeps its own order). NaN in an optional column: empty."""
    cols = _all_columns()
    index = {c: i for i, c in enumerate(cols)}
    rows = []
    for kind, t, values in blocks:
        names = KIND_COLUMNS[kind]
        arrays = [np.asarray(values[c], dtype=float) if c in values else None for c in names]
        for i in range(len(t)):
            r = [""] * len(cols)
            r[0] = str(int(t[i]))
            r[1] = kind
            for c, a in zip(names, arrays):
                if a is not None:
                    r[index[c]] = _fmt(a[i], c in INTEGER)
            rows.append((int(t[i]), r))
    rows.sort(key=lambda x: x[0])
    with open(path, "w", newline="") as f:
        f.write(SENSOR_MAGIC + "\n")
        for c in comments:
            f.write("# " + c + "\n")
        if origin is not None:
            f.write("# origin %.9f %.9f %.4f\n" % tuple(origin))
        f.write(",".join(cols) + "\n")
        for _, r in rows:
            f.write(",".join(r) + "\n")
    return len(rows)


def write_reference_csv(path, t_us, q, pos=None, vel=None, source=None, origin=None, comments=()):
    """Reference rows: attitude quaternion (body to NED) at t_us, optional NED position and
    velocity (NaN: empty, when the source has none at that time)."""
    from .frames import euler_zyx  # noqa: PLC0415 (keeps this module free of the frames import)
    q = np.asarray(q, dtype=float)
    roll, pitch, yaw = euler_zyx(q)
    n = len(t_us)
    pos = np.full((n, 3), np.nan) if pos is None else np.asarray(pos, dtype=float)
    vel = np.full((n, 3), np.nan) if vel is None else np.asarray(vel, dtype=float)
    with open(path, "w", newline="") as f:
        f.write(REFERENCE_MAGIC + "\n")
        if source:
            f.write("# source %s\n" % source)
        for c in comments:
            f.write("# " + c + "\n")
        if origin is not None:
            f.write("# origin %.9f %.9f %.4f\n" % tuple(origin))
        f.write(",".join(REFERENCE_COLUMNS) + "\n")
        for i in range(n):
            vals = [q[i, 0], q[i, 1], q[i, 2], q[i, 3], roll[i], pitch[i], yaw[i], *pos[i], *vel[i]]
            f.write(str(int(t_us[i])) + "," + ",".join(_fmt(v) for v in vals) + "\n")
    return n


def _number(text, path, line, col, integer=False):
    try:
        v = int(text) if integer else float(text)
    except ValueError:
        raise FormatError(f"{path}:{line}: column '{col}': not a number: '{text}'") from None
    if not integer and not math.isfinite(v):
        raise FormatError(f"{path}:{line}: column '{col}': not finite: '{text}'")
    return v


def _open_versioned(path, magic, what):
    """The file opened past its version line; FormatError when it cannot be opened or is not one."""
    try:
        f = open(path, newline="")
    except OSError as e:
        raise FormatError(f"{path}: cannot open: {e.strerror}") from None
    first = f.readline().rstrip("\r\n")
    if first != magic:
        f.close()
        raise FormatError(f"{path}:1: not a heliest {what} (first line '{first[:60]}', expected '{magic}')")
    return f


def read_sensor_csv(path, kinds=None):
    """{kind: {"time_us": int64 array, column: float array}} for the kinds asked (all if None).
    Raises FormatError naming the file, line and column of the first bad field."""
    wanted = set(KIND_COLUMNS) if kinds is None else set(kinds)
    out = {k: {"time_us": [], **{c: [] for c in KIND_COLUMNS[k]}} for k in wanted}
    with _open_versioned(path, SENSOR_MAGIC, "sensor CSV version 2") as f:
        lineno = 1
        header = None
        reader = csv.reader(f)
        for fields in reader:
            lineno = reader.line_num + 1
            if not fields or (fields[0].startswith("#")):
                continue
            if header is None:
                header = {name.strip(): i for i, name in enumerate(fields)}
                for need in ("time_us", "kind"):
                    if need not in header:
                        raise FormatError(f"{path}:{lineno}: header has no column '{need}'")
                for k in wanted:
                    missing = [c for c in KIND_COLUMNS[k] if c not in header]
                    if missing:
                        # A kind whose columns are absent cannot occur: only an error if a row has it.
                        out[k]["_missing"] = missing
                continue
            if len(fields) != len(header):
                raise FormatError(f"{path}:{lineno}: {len(fields)} fields, the header has {len(header)}")
            kind = fields[header["kind"]].strip()
            if kind not in KIND_COLUMNS:
                raise FormatError(f"{path}:{lineno}: column 'kind': unknown kind '{kind}'")
            if kind not in wanted:
                continue
            d = out[kind]
            if "_missing" in d:
                raise FormatError(f"{path}:{lineno}: a '{kind}' row, but the header lacks {d['_missing']}")
            d["time_us"].append(_number(fields[header["time_us"]], path, lineno, "time_us", integer=True))
            for c in KIND_COLUMNS[kind]:
                text = fields[header[c]].strip()
                if text == "":
                    if c not in OPTIONAL:
                        raise FormatError(f"{path}:{lineno}: column '{c}': empty in a '{kind}' row")
                    d[c].append(math.nan)
                else:
                    d[c].append(_number(text, path, lineno, c))
        if header is None:
            raise FormatError(f"{path}: no header row")
    result = {}
    for k, d in out.items():
        d.pop("_missing", None)
        t = np.asarray(d.pop("time_us"), dtype=np.int64)
        if t.size > 1 and np.any(np.diff(t) < 0):
            i = int(np.argmax(np.diff(t) < 0)) + 1
            raise FormatError(f"{path}: '{k}' rows not time-ordered (row {i} of that kind goes back in time)")
        result[k] = {"time_us": t, **{c: np.asarray(v, dtype=float) for c, v in d.items()}}
    return result


def read_reference_csv(path):
    """({column: float array, "time_us": int64 array}, {"source": str, "origin": tuple or None});
    empty fields are NaN. Raises FormatError naming the file, line and column."""
    meta = {"source": None, "origin": None}
    cols = {c: [] for c in REFERENCE_COLUMNS}
    with _open_versioned(path, REFERENCE_MAGIC, "reference CSV version 1") as f:
        header = None
        for lineno, line in enumerate(f, start=2):
            line = line.rstrip("\r\n")
            if line.startswith("#"):
                words = line[1:].split()
                if words[:1] == ["source"] and len(words) == 2:
                    meta["source"] = words[1]
                elif words[:1] == ["origin"] and len(words) == 4:
                    meta["origin"] = tuple(_number(w, path, lineno, "origin") for w in words[1:])
                continue
            fields = line.split(",")
            if header is None:
                if fields != REFERENCE_COLUMNS:
                    raise FormatError(f"{path}:{lineno}: header is not {','.join(REFERENCE_COLUMNS)}")
                header = fields
                continue
            if len(fields) != len(REFERENCE_COLUMNS):
                raise FormatError(f"{path}:{lineno}: {len(fields)} fields, the header has {len(REFERENCE_COLUMNS)}")
            cols["time_us"].append(_number(fields[0], path, lineno, "time_us", integer=True))
            for c, text in zip(REFERENCE_COLUMNS[1:], fields[1:]):
                cols[c].append(math.nan if text == "" else _number(text, path, lineno, c))
    out = {c: np.asarray(v, dtype=float) for c, v in cols.items()}
    out["time_us"] = np.asarray(cols["time_us"], dtype=np.int64)
    return out, meta
