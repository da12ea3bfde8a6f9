"""Hard- and soft-iron calibration by an ellipsoid fit (numpy): readings m lie on
(m - b)^T A (m - b) = 1 with A symmetric positive definite; with W = F A^(1/2) (symmetric),
|W (m - b)| = F, the field strength. b is the hard-iron offset, W the soft-iron correction
(heliest's settings: corrected = soft_iron (reading - hard_iron))."""
import numpy as np


class FitError(Exception):
    pass


def fit_ellipsoid(m, weights=None):
    """(b, A) of the ellipsoid through the readings m (n x 3), by linear least squares on the
    quadric a x^2 + b y^2 + c z^2 + 2 d xy + 2 e xz + 2 f yz + 2 g x + 2 h y + 2 i z = 1, with the
    readings centred and scaled first (for conditioning); optional weights per reading."""
    m = np.asarray(m, dtype=float)
    if m.ndim != 2 or m.shape[1] != 3 or m.shape[0] < 9:
        raise FitError(f"need at least 9 three-axis readings, got {m.shape[0] if m.ndim == 2 else 0}")
    c0 = m.mean(axis=0)
    s0 = np.sqrt(np.mean(np.sum((m - c0) ** 2, axis=1)))
    if not s0 > 0:
        raise FitError("all readings are the same: no rotation (or a zero field)")
    x, y, z = ((m - c0) / s0).T
    d = np.stack([x * x, y * y, z * z, 2 * x * y, 2 * x * z, 2 * y * z, 2 * x, 2 * y, 2 * z], axis=1)
    sv = np.linalg.svd(d, compute_uv=False)
    if sv[-1] < 1e-6 * sv[0]:
        raise FitError("the readings do not determine an ellipsoid (rotations about too few axes)")
    sw = np.ones(x.size) if weights is None else np.sqrt(np.asarray(weights, dtype=float))
    v, *_ = np.linalg.lstsq(d * sw[:, None], sw, rcond=None)
    q = np.array([[v[0], v[3], v[4]], [v[3], v[1], v[5]], [v[4], v[5], v[2]]])
    lin = v[6:9]
    try:
        centre = -np.linalg.solve(q, lin)
    except np.linalg.LinAlgError:
        raise FitError("degenerate quadric: not an ellipsoid") from None
    k = 1.0 + centre @ q @ centre
    a = q / k
    ev = np.linalg.eigvalsh(a)
    if not np.all(ev > 0):
        raise FitError("the fitted quadric is not an ellipsoid (too little of the sphere covered?)")
    # back to the readings' units
    return c0 + s0 * centre, a / s0 ** 2


def sqrtm_spd(a):
    w, v = np.linalg.eigh(a)
    return (v * np.sqrt(w)) @ v.T


def direction_weights(m, cells=100):
    """Weights that give each direction cell of the raw readings the same total weight, so that a
    long stretch at rest does not outweigh the rotations."""
    u = np.asarray(m, dtype=float)
    u = u / np.linalg.norm(u, axis=1, keepdims=True)
    cell = np.argmax(u @ fibonacci_sphere(cells).T, axis=1)
    counts = np.bincount(cell, minlength=cells)
    return 1.0 / counts[cell]


def calibrate(m, field=None):
    """(b, W, F): hard iron, symmetric soft iron and the field strength. F given (e.g. from the World
    Magnetic Model, gauss) or, by default, the one with det W = 1 (the fit's geometric-mean radius).
    Readings weighted so that each direction cell counts the same (direction_weights)."""
    b, a = fit_ellipsoid(m, direction_weights(m))
    root = sqrtm_spd(a)
    f = float(np.linalg.det(root) ** (-1.0 / 3.0)) if field is None else float(field)
    return b, f * root, f


def residual(m, b, w, f):
    """RMS of |W (m - b)| - F, relative to F."""
    r = np.linalg.norm((np.asarray(m) - b) @ np.asarray(w).T, axis=1) - f
    return float(np.sqrt(np.mean(r ** 2)) / f)


def fibonacci_sphere(n):
    i = np.arange(n) + 0.5
    phi = np.arccos(1 - 2 * i / n)
    theta = np.pi * (1 + 5 ** 0.5) * i
    return np.stack([np.cos(theta) * np.sin(phi), np.sin(theta) * np.sin(phi), np.cos(phi)], axis=1)


def coverage(u, cells=100):
    """Fraction of `cells` equal-area cells of the sphere (nearest of a Fibonacci lattice) that the
    unit vectors u reach, and the smallest eigenvalue of mean(u u^T) (1/3 for a full sphere, 0 when
    the directions lie in a plane)."""
    u = np.asarray(u, dtype=float)
    u = u / np.linalg.norm(u, axis=1, keepdims=True)
    centres = fibonacci_sphere(cells)
    hit = np.unique(np.argmax(u @ centres.T, axis=1))
    spread = float(np.linalg.eigvalsh(u.T @ u / u.shape[0])[0])
    return hit.size / cells, spread
