"""The noise model of the Allan variance and its fit: AVAR(tau) = N^2 / tau + B^2 (2 ln 2 / pi)
+ K^2 tau / 3 (angle or velocity random walk N, bias instability B, rate random walk K; IEEE Std
952 annex C). N is the value of the slope -1/2 line at tau = 1 s, K that of the slope +1/2 line at
tau = 3 s. Fitted by non-negative weighted least squares on the Allan variances; each variance's
standard error is taken as AVAR * 2 / sqrt(2 (n / m - 1)) (twice the Allan deviation's relative
error 1/sqrt(2 (n/m - 1)) for n samples at cluster size m).

The bound on each fitted term: the fit is linear in the variances, x = C avar, so whatever the
correlation between the variances at different tau, sd(x_j) <= sum_i |C_ji| sd(avar_i) (the
triangle inequality for standard deviations). rel_bound() gives that bound, relative, for N and K."""
import math

import numpy as np
from scipy.optimize import nnls

B_FACTOR = 2.0 * math.log(2.0) / math.pi


def relative_error(n, m):
    """The Allan deviation's relative error at cluster size m with n samples."""
    return 1.0 / np.sqrt(2.0 * np.maximum(n / np.asarray(m, dtype=float) - 1.0, 1e-9))


def design(taus, with_b=True):
    cols = [1.0 / taus, np.full_like(taus, B_FACTOR), taus / 3.0]
    if not with_b:
        cols.pop(1)
    return np.stack(cols, axis=-1)


def _solve(a, avar, sd):
    aw = a / sd[:, None]
    x, _ = nnls(aw, avar / sd)
    return x


def fit(taus, avar, n, m, with_b=True):
    """{'N', 'B', 'K'} (B None without the term) and the fit's pieces for rel_bound()."""
    taus = np.asarray(taus, dtype=float)
    avar = np.asarray(avar, dtype=float)
    a = design(taus, with_b)
    rel = 2.0 * relative_error(n, m)
    x = _solve(a, avar, avar * rel)
    for _ in range(2):  # re-weight with the model's variances (the measured ones bias the weights)
        model = a @ x
        x = _solve(a, avar, np.maximum(model, 1e-300) * rel)
    n2, k2 = x[0], x[-1]
    out = {"N": math.sqrt(n2), "K": math.sqrt(k2), "B": math.sqrt(x[1]) if with_b else None, "x": x,
           "with_b": with_b}
    return out


def rel_bound(taus, n, m, params, with_b=True):
    """Upper bounds on the relative standard errors of N and K for the true (or fitted) params
    (dict with N, K, and B if with_b), by the triangle inequality over the linear fit."""
    taus = np.asarray(taus, dtype=float)
    a = design(taus, with_b)
    xs = [params["N"] ** 2] + ([params.get("B", 0.0) ** 2] if with_b else []) + [params["K"] ** 2]
    x = np.asarray(xs)
    sd = (a @ x) * 2.0 * relative_error(n, m)
    active = x > 0
    if not np.any(active):
        return {"N": math.inf, "K": math.inf}
    aw = a[:, active] / sd[:, None]
    c = np.linalg.pinv(aw) / sd[None, :]  # x_active = c @ avar
    bound = np.abs(c) @ sd
    full = np.full(x.size, math.inf)
    full[active] = bound
    # sd(sqrt(v)) / sqrt(v) = sd(v) / (2 v)
    rn = full[0] / (2 * x[0]) if x[0] > 0 else math.inf
    rk = full[-1] / (2 * x[-1]) if x[-1] > 0 else math.inf
    return {"N": rn, "K": rk}


def k_upper_bound(taus, adev, n, m):
    """When K is not identified: AVAR >= K^2 tau / 3 at every tau, so K <= min over tau of
    adev sqrt(3 / tau) (1 + 2 relative errors): an upper bound a short log can give."""
    taus = np.asarray(taus, dtype=float)
    u = np.asarray(adev) * np.sqrt(3.0 / taus) * (1 + 2 * relative_error(n, m))
    return float(np.min(u))
