"""The theory module (libdsmc/dsmc-theory.h) over numpy: every function
takes scalars or arrays, broadcasts them against each other like a numpy
ufunc, and calls the C function once per element, so each element equals
the C result exactly.  Scalars in give Python scalars out.

A bad argument raises dsmc.InvalidArgument naming the element; pass
errors="nan" to get NaN (and -1 for integer fields) there instead.  The tail
and root functions return their "no such tail / no root" outcomes in the
result (stability, why), as the C functions do, rather than raising."""
import ctypes
import dataclasses
import numbers

import numpy as np

from . import _capi
from .errors import error, strerror

lib = _capi.lib

UNSTABLE, MARGINAL, STABLE = -1, 0, 1
SIGMA_BELOW_1, SIGMA_1, SIGMA_ABOVE_1 = -1, 0, 1
ROOT_FOUND, ROOT_ELASTIC, ROOT_NO_CROSSING, ROOT_TRIVIAL_ONLY, ROOT_LIMIT, ROOT_SOLVER = range(6)
METHOD_ZERO, METHOD_CLOSED_FORM, METHOD_GAUSS_SUM, METHOD_GSL_2F1, METHOD_QUADRATURE = range(5)
MARGINAL_TOL = _capi.THEORY_MARGINAL_TOL
SIGMA1_TOL = _capi.THEORY_SIGMA1_TOL
S_MAX = _capi.THEORY_S_MAX

_INT_MIN, _INT_MAX = -2**31, 2**31 - 1


def _as_dim(x):
    """The dimension argument as an int64 array: integers only (an integral
    float such as 2.0 is accepted), within the range of a C int."""
    a = np.asarray(x)
    if a.dtype.kind == "b" or a.dtype.kind not in "iuf":
        raise TypeError("d must be an integer (or integer array), not %s" % a.dtype)
    if a.dtype.kind == "f":
        if not np.all(np.isfinite(a) & (a == np.round(a))):
            raise TypeError("d must be integral")
    if a.size and not (np.all(a >= _INT_MIN) and np.all(a <= _INT_MAX)):
        raise error(_capi.EINVAL, "d is outside the range of a C int")
    return a.astype(np.int64)


def _as_real(x, name):
    a = np.asarray(x)
    if a.dtype.kind not in "iuf":
        raise TypeError("%s must be a real number or array, not %s" % (name, a.dtype))
    return a.astype(np.float64)


def _inputs(fname, names, values, errors="raise"):
    """The arguments broadcast to one shape and flattened: (flat arrays,
    shape, whether every argument was a scalar)."""
    if errors not in ("raise", "nan"):
        raise ValueError("errors is 'raise' or 'nan', not %r" % (errors,))
    if len(values) != len(names):
        raise TypeError("%s takes %d arguments (%s), %d given"
                        % (fname, len(names), ", ".join(names), len(values)))
    arrs = [_as_dim(v) if n == "d" else _as_real(v, n) for n, v in zip(names, values)]
    shape = np.broadcast_shapes(*(a.shape for a in arrs))
    flat = [np.broadcast_to(a, shape).ravel() for a in arrs]
    scalar = all(np.ndim(v) == 0 for v in values)
    return flat, shape, scalar


def _call_args(names, flat, k):
    return [int(a[k]) if n == "d" else float(a[k]) for n, a in zip(names, flat)]


def _describe(fname, names, args, k, shape):
    where = "" if shape == () else " (element %s)" % (np.unravel_index(k, shape),)
    return "%s(%s)%s" % (fname, ", ".join("%s=%r" % p for p in zip(names, args)), where)


def _scalar_fn(cname, names, outs, ok=(0,), hint=""):
    """Wraps int f(args..., T *out1, ...) returning arrays of out types."""
    cfunc = getattr(lib, cname)

    def fn(*values, errors="raise"):
        flat, shape, scalar = _inputs(fn.__name__, names, values, errors)
        n = flat[0].size if flat else 1
        res = [np.empty(n, dtype=np.float64 if t is ctypes.c_double else np.int64)
               for t in outs]
        cells = [t() for t in outs]
        refs = [ctypes.byref(c) for c in cells]
        for k in range(n):
            args = _call_args(names, flat, k)
            st = cfunc(*args, *refs)
            if st not in ok:
                if errors == "raise":
                    raise error(st, "%s: %s%s" % (_describe(cname, names, args, k, shape),
                                                  strerror(st), hint))
                for r in res:
                    r[k] = np.nan if r.dtype.kind == "f" else -1
                continue
            for r, c in zip(res, cells):
                r[k] = c.value
        out = [r.reshape(shape) for r in res]
        if scalar:
            out = [r.item() for r in out]
        return out[0] if len(out) == 1 else tuple(out)

    return fn


_MODEL_HINT = " (needs d >= 1, sigma > -1, 0 <= alpha <= 1)"


def _struct_fn(cname, names, ctype, result_cls, ok, hint=""):
    """Wraps int f(args..., struct *out) returning result_cls of arrays."""
    cfunc = getattr(lib, cname)
    fields = [f for f, _ in ctype._fields_]

    def fn(*values, errors="raise"):
        flat, shape, scalar = _inputs(fn.__name__, names, values, errors)
        n = flat[0].size
        types = dict(ctype._fields_)
        res = {f: np.empty(n, dtype=np.float64 if types[f] is ctypes.c_double else np.int64)
               for f in fields}
        status = np.empty(n, dtype=np.int64)
        cell = ctype()
        for k in range(n):
            args = _call_args(names, flat, k)
            ctypes.memset(ctypes.byref(cell), 0, ctypes.sizeof(cell))
            st = cfunc(*args, ctypes.byref(cell))
            status[k] = st
            if st not in ok:
                if errors == "raise":
                    raise error(st, "%s: %s%s" % (_describe(cname, names, args, k, shape),
                                                  strerror(st), hint))
                for f in fields:
                    res[f][k] = np.nan if res[f].dtype.kind == "f" else -1
                continue
            for f in fields:
                res[f][k] = getattr(cell, f)
        out = {f: r.reshape(shape) for f, r in res.items()}
        out["status"] = status.reshape(shape)
        if scalar:
            out = {f: r.item() for f, r in out.items()}
        return result_cls(**out)

    return fn


# ---- angular averages and eigenvalues ----
beta_s = _scalar_fn("dsmc_theory_beta", ("d", "s"), [ctypes.c_double],
                    hint=" (needs d >= 1, s > -1)")
beta_s.__name__ = "beta_s"
beta_s.__doc__ = "beta_s(d, s) = <|a.n|^s> over the unit sphere in d dimensions."

lambda2 = _scalar_fn("dsmc_theory_lambda2", ("d", "sigma", "alpha"), [ctypes.c_double],
                     hint=_MODEL_HINT)
lambda2.__name__ = "lambda2"
lambda2.__doc__ = "lambda_2 = 2 p q beta_(sigma+2), the energy decay rate."

lambda_s = _scalar_fn("dsmc_theory_lambda", ("d", "sigma", "alpha", "s"), [ctypes.c_double],
                      hint=_MODEL_HINT[:-1] + ", s >= 0)")
lambda_s.__name__ = "lambda_s"
lambda_s.__doc__ = "The eigenvalue lambda_s(d, sigma, alpha, s), s >= 0, lambda_0 = 0."

lambda_ex = _scalar_fn("dsmc_theory_lambda_ex", ("d", "sigma", "alpha", "s"),
                       [ctypes.c_double, ctypes.c_int], hint=_MODEL_HINT[:-1] + ", s >= 0)")
lambda_ex.__name__ = "lambda_ex"
lambda_ex.__doc__ = ("(lambda_s, method): the eigenvalue and which method computed it "
                     "(METHOD_ZERO, METHOD_CLOSED_FORM, METHOD_GAUSS_SUM, METHOD_GSL_2F1, "
                     "METHOD_QUADRATURE).")

lambda_quad = _scalar_fn("dsmc_theory_lambda_quad", ("d", "sigma", "alpha", "s"),
                         [ctypes.c_double, ctypes.c_double], hint=_MODEL_HINT[:-1] + ", s >= 0)")
lambda_quad.__name__ = "lambda_quad"
lambda_quad.__doc__ = "(lambda_s, abserr) by direct quadrature of the angular average (an oracle)."

# ---- stability ----
b_wn = _scalar_fn("dsmc_theory_b_wn", ("nu",), [ctypes.c_double])
b_wn.__name__ = "b_wn"
b_wn.__doc__ = "b_WN = 1 + nu/2."
b_nf = _scalar_fn("dsmc_theory_b_nf", ("nu", "theta"), [ctypes.c_double])
b_nf.__name__ = "b_nf"
b_nf.__doc__ = "b_NF = 1 + nu - theta."
classify = _scalar_fn("dsmc_theory_classify", ("b",), [ctypes.c_int])
classify.__name__ = "classify"
classify.__doc__ = "UNSTABLE (-1, b < 0), MARGINAL (0, |b| < MARGINAL_TOL) or STABLE (1)."


def check_model(d, sigma, alpha):
    """True where (d, sigma, alpha) is a valid model (elementwise)."""
    flat, shape, scalar = _inputs("check_model", ("d", "sigma", "alpha"), (d, sigma, alpha))
    out = np.array([lib.dsmc_theory_check_model(*_call_args(("d", "sigma", "alpha"), flat, k))
                    == 0 for k in range(flat[0].size)], dtype=bool).reshape(shape)
    return bool(out) if scalar else out


# ---- tails ----
@dataclasses.dataclass(frozen=True)
class Tail:
    """dsmc_theory_tail, one array per field; status is the C status per
    element (0 stable, dsmc.EUNSTABLE for b < 0, dsmc.ERANGE for b = 0 or
    alpha = 1, where only b and stability are set)."""
    b: object
    stability: object
    regime: object
    beta_b: object
    beta: object
    b_prime: object
    beta_prime_zero: object
    chi: object
    chi_seed: object
    status: object


_TAIL_OK = (0, _capi.EUNSTABLE, _capi.ERANGE)
tail_wn = _struct_fn("dsmc_theory_tail_wn", ("d", "sigma", "alpha", "nu", "g_moment"),
                     _capi.dsmc_theory_tail, Tail, _TAIL_OK)
tail_wn.__name__ = "tail_wn"
tail_wn.__doc__ = "Stretched-exponential tail under white noise: a Tail of arrays."
tail_nf = _struct_fn("dsmc_theory_tail_nf",
                     ("d", "sigma", "alpha", "nu", "theta", "g_moment", "c_moment"),
                     _capi.dsmc_theory_tail, Tail, _TAIL_OK)
tail_nf.__name__ = "tail_nf"
tail_nf.__doc__ = "Stretched-exponential tail under negative friction: a Tail of arrays."

chi_wn = _scalar_fn("dsmc_theory_chi_wn", ("d", "alpha", "nu"), [ctypes.c_double])
chi_wn.__name__ = "chi_wn"
chi_wn.__doc__ = "chi_WN = -nu/4 + (d-1) q^2 / (2 (1-q^2)) for WN at sigma = 1 (doc/theory.md)."
chi_wn_seed = _scalar_fn("dsmc_theory_chi_wn_seed", ("d", "alpha", "nu"), [ctypes.c_double])
chi_wn_seed.__name__ = "chi_wn_seed"
chi_wn_seed.__doc__ = "The seed's printed WN chi: -nu/4 - (d-1) q^2 / (2 (1-q^2))."
chi_wn_alt = _scalar_fn("dsmc_theory_chi_wn_alt", ("d", "alpha", "nu"), [ctypes.c_double])
chi_wn_alt.__name__ = "chi_wn_alt"
chi_wn_alt.__doc__ = "Former name of chi_wn."
k_sigma = _scalar_fn("dsmc_theory_k_sigma", ("d", "sigma", "alpha", "beta_b"),
                     [ctypes.c_double], hint=_MODEL_HINT[:-1] + ", beta_b > 0)")
k_sigma.__name__ = "k_sigma"
k_sigma.__doc__ = "K_sigma, the grazing-collision gain of the tail's sub-leading term."
sonine_a2_cooling = _scalar_fn("dsmc_theory_sonine_a2_cooling", ("d", "alpha"),
                               [ctypes.c_double])
sonine_a2_cooling.__name__ = "sonine_a2_cooling"
sonine_a2_cooling.__doc__ = "Hard spheres, first Sonine approximation: a2 of the cooling state."
sonine_a2_wn = _scalar_fn("dsmc_theory_sonine_a2_wn", ("d", "alpha"), [ctypes.c_double])
sonine_a2_wn.__name__ = "sonine_a2_wn"
sonine_a2_wn.__doc__ = "Hard spheres, first Sonine approximation: a2 under white noise."

# ---- power laws at marginal stability ----
te_wn = _scalar_fn("dsmc_theory_te_wn", ("d", "sigma", "alpha", "s"), [ctypes.c_double],
                   hint=_MODEL_HINT)
te_wn.__name__ = "te_wn"
te_wn.__doc__ = "G_WN(s) = lambda_s - s (s+d-2) lambda_2 / (4d)."
te_nf = _scalar_fn("dsmc_theory_te_nf", ("d", "sigma", "alpha", "gamma_theta", "s"),
                   [ctypes.c_double], hint=_MODEL_HINT)
te_nf.__name__ = "te_nf"
te_nf.__doc__ = "G_NF(s) = lambda_s - (s/2) lambda_2 Gamma."


@dataclasses.dataclass(frozen=True)
class Root:
    """dsmc_theory_root, one array per field: s*, the tail exponent a,
    residual, bracket lo/hi, evaluations, why (ROOT_FOUND or the reason
    there is none, see reason()), and the C status."""
    s: object
    a: object
    residual: object
    lo: object
    hi: object
    evaluations: object
    why: object
    status: object

    def reason(self):
        """English description(s) of why, as the library words them."""
        if np.ndim(self.why) == 0:
            return root_reason(self.why)
        return np.vectorize(root_reason, otypes=[object])(self.why)


_ROOT_OK = (0, _capi.ENUMERIC)
root_wn = _struct_fn("dsmc_theory_root_wn", ("d", "sigma", "alpha"), _capi.dsmc_theory_root,
                     Root, _ROOT_OK, hint=_MODEL_HINT)
root_wn.__name__ = "root_wn"
root_wn.__doc__ = "WN at nu = -2: the largest root s* and the power-law exponent a = s* + d - 2."
root_nf = _struct_fn("dsmc_theory_root_nf", ("d", "sigma", "alpha", "theta", "gamma_theta"),
                     _capi.dsmc_theory_root, Root, _ROOT_OK, hint=_MODEL_HINT)
root_nf.__name__ = "root_nf"
root_nf.__doc__ = "NF at nu = theta - 1: the largest root and a = s* + d + theta - 1."
root_source = _struct_fn("dsmc_theory_root_source", ("d", "sigma", "alpha", "nu"),
                         _capi.dsmc_theory_root, Root, _ROOT_OK, hint=_MODEL_HINT)
root_source.__name__ = "root_source"
root_source.__doc__ = "Energy source: the root of lambda_s = 0 in (0, 2) and a = s* + d + nu."


def root_reason(why):
    """The library's English description of a root 'why' code."""
    if isinstance(why, bool) or not isinstance(why, numbers.Integral):
        raise TypeError("why must be an integer")
    if not _INT_MIN <= why <= _INT_MAX:
        raise ValueError("why is outside the range of a C int")
    return _capi.text(lib.dsmc_theory_root_reason(int(why)))


# ---- Maxwell kernels ----
@dataclasses.dataclass(frozen=True)
class MaxwellMoments:
    """dsmc_theory_maxwell, one array per field: lambda2, A, B, R_wn, a2_wn,
    hcs_finite, R_hcs, a2_hcs (NaN where the cooling state's <c^4> is
    infinite), and the C status."""
    lambda2: object
    A: object
    B: object
    R_wn: object
    a2_wn: object
    hcs_finite: object
    R_hcs: object
    a2_hcs: object
    status: object


maxwell_moments = _struct_fn("dsmc_theory_maxwell_moments", ("d", "sigma", "alpha"),
                             _capi.dsmc_theory_maxwell, MaxwellMoments, (0,), hint=_MODEL_HINT)
maxwell_moments.__name__ = "maxwell_moments"
maxwell_moments.__doc__ = ("Exact stationary fourth moment of Maxwell kernels (nu = 0): "
                           "a MaxwellMoments of arrays.")



def _optional_scalar_fn(cname, names, outs, name, doc):
    """_scalar_fn where the loaded libdsmc has cname; NotImplementedError naming it otherwise."""
    if _capi.has(cname):
        fn = _scalar_fn(cname, names, outs)
    else:
        def fn(*values, errors="raise"):
            _capi.need(cname)
    fn.__name__, fn.__doc__ = name, doc
    return fn


# ---- Maxwellian moments (the stand-ins for measured ones) ----
maxwell_c_moment = _optional_scalar_fn(
    "dsmc_theory_maxwell_c_moment", ("d", "s"), [ctypes.c_double], "maxwell_c_moment",
    "<c^s> = Gamma((d+s)/2) / Gamma(d/2) of the scaled Maxwellian pi^(-d/2) exp(-c^2); s > -d.")
maxwell_g_moment = _optional_scalar_fn(
    "dsmc_theory_maxwell_g_moment", ("d", "s"), [ctypes.c_double], "maxwell_g_moment",
    "<<g^s>> = 2^(s/2) <c^s>, g = |c1 - c2| of two independent Maxwellian particles; s > -d.")

# ---- temperature laws ----
@dataclasses.dataclass(frozen=True)
class Cooling:
    """dsmc_theory_cooling, one array per field: rate0 (-d ln T/dt at t = 0),
    t0 (T = T0 (1 + t/t0)^(-2/nu); inf for nu = 0), exponent (2/nu),
    per_collision (-d ln T / d collisions per particle), and the C status."""
    rate0: object
    t0: object
    exponent: object
    per_collision: object
    status: object


if _capi.has("dsmc_theory_haff"):
    haff = _struct_fn("dsmc_theory_haff",
                      ("d", "sigma", "alpha", "nu", "g_moment", "g_nu_moment", "T0"),
                      _capi.dsmc_theory_cooling, Cooling, (0, _capi.ERANGE), hint=_MODEL_HINT)
else:
    def haff(*values, errors="raise"):
        _capi.need("dsmc_theory_haff")
haff.__name__ = "haff"
haff.__doc__ = ("Haff's law of free cooling from the scaled pair moments <<g^(nu+2)>> and "
                "<<g^nu>> and T0: a Cooling of arrays.")
wn_temperature = _optional_scalar_fn(
    "dsmc_theory_wn_temperature", ("d", "sigma", "alpha", "nu", "D", "g_moment"),
    [ctypes.c_double], "wn_temperature",
    "Steady temperature under white noise of strength D, (4 d D / (lambda_2 <<g^(nu+2)>>))^"
    "(2/(nu+2)) / 2; 2 D / lambda_2 for nu = 0.")


def tail_terms(d, sigma, alpha, nu, g_moment, theta=None, c_moment=None):
    """The sub-leading series of a stable tail, ln f = -beta c^b + sum_j beta_j
    c^(b_j) + chi ln c: a dict with b, beta, b_j, beta_j (lists) and chi.
    White noise without theta, negative friction with theta and c_moment
    (doc/theory.md, "The sub-leading series").  Scalars only."""
    _capi.need("dsmc_theory_terms_wn")
    nf = theta is not None
    if nf and c_moment is None:
        raise TypeError("tail_terms: negative friction needs c_moment with theta")
    t = _capi.dsmc_theory_tail()
    d, sigma, alpha, nu, g_moment = (int(d), float(sigma), float(alpha), float(nu),
                                     float(g_moment))
    st = (lib.dsmc_theory_tail_nf(d, sigma, alpha, nu, float(theta), g_moment,
                                  float(c_moment), ctypes.byref(t)) if nf else
          lib.dsmc_theory_tail_wn(d, sigma, alpha, nu, g_moment, ctypes.byref(t)))
    if st:
        raise error(st, "tail_terms: no stretched tail for d=%d, sigma=%r, alpha=%r, nu=%r: %s"
                    % (d, sigma, alpha, nu, strerror(st)))
    cap = 64
    bj, betaj = (ctypes.c_double * cap)(), (ctypes.c_double * cap)()
    n, chi = ctypes.c_size_t(), ctypes.c_double()
    args = (ctypes.byref(t), d, sigma, alpha) + ((float(theta),) if nf else ())
    fn = lib.dsmc_theory_terms_nf if nf else lib.dsmc_theory_terms_wn
    st = fn(*args, cap, bj, betaj, ctypes.byref(n), ctypes.byref(chi))
    if st:
        raise error(st, "tail_terms: %s" % strerror(st))
    m = min(n.value, cap)
    return {"b": t.b, "beta": t.beta, "b_j": list(bj[:m]), "beta_j": list(betaj[:m]),
            "chi": chi.value}

__all__ = ["beta_s", "lambda2", "lambda_s", "lambda_ex", "lambda_quad", "b_wn", "b_nf",
           "classify", "check_model", "tail_wn", "tail_nf", "tail_terms", "chi_wn", "chi_wn_seed",
           "chi_wn_alt", "k_sigma", "sonine_a2_cooling", "sonine_a2_wn", "te_wn", "te_nf",
           "root_wn", "root_nf", "root_source", "root_reason", "maxwell_moments",
           "maxwell_c_moment", "maxwell_g_moment", "haff", "wn_temperature", "Cooling", "Tail", "Root",
           "MaxwellMoments"]
