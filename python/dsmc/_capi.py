"""The C API as ctypes sees it: the one place that mirrors libdsmc/dsmc.h
and libdsmc/dsmc-theory.h.  When a struct or a prototype changes in C, this
file is the one edit on the Python side.

Finding the library, in order:
  1. $DSMC_LIBRARY, a path to libdsmc.so (the build tree's tests set it);
  2. the libdir recorded by `make` in _config.py, relative to this package
     (so an installed tree that was moved or staged with DESTDIR still finds
     its own library), then as the absolute path of the install;
  3. libdsmc.so.0 on the dynamic loader's usual path.
"""
import ctypes
import os
from ctypes import (POINTER, Structure, c_char_p, c_double, c_int, c_size_t,
                    c_uint64, c_void_p)

try:
    from . import _config
except ImportError:  # the source tree: nothing recorded, use $DSMC_LIBRARY
    _config = None

SONAME = "libdsmc.so.0"
#: The major version this package was written for (DSMC_VERSION_MAJOR).
VERSION_MAJOR = 0


def _candidates():
    env = os.environ.get("DSMC_LIBRARY")
    if env:
        return [env]
    found = []
    if _config is not None and getattr(_config, "LIBDIR_FROM_PACKAGE", None):
        here = os.path.dirname(os.path.abspath(__file__))
        found.append(os.path.normpath(os.path.join(here, _config.LIBDIR_FROM_PACKAGE, SONAME)))
    if _config is not None and getattr(_config, "LIBDIR", None):
        found.append(os.path.join(_config.LIBDIR, SONAME))
    found.append(SONAME)
    return found


def _load():
    tried = []
    for path in _candidates():
        try:
            return ctypes.CDLL(path), path
        except OSError as e:
            tried.append("%s (%s)" % (path, e))
    raise ImportError("dsmc: cannot load libdsmc; tried " + "; ".join(tried)
                      + ". Set DSMC_LIBRARY to the path of libdsmc.so.")


lib, LIBRARY_PATH = _load()

# ---- structs (field order and types exactly as in the headers) ----------


class dsmc_state(Structure):
    _fields_ = [("dim", c_int), ("particles", c_size_t), ("time", c_double),
                ("log_time", c_double), ("collisions", c_double),
                ("temperature", c_double), ("log_v0", c_double),
                ("candidates", c_double), ("accepted", c_double),
                ("energy_lost", c_double), ("energy_injected", c_double)]


class dsmc_work(Structure):
    _fields_ = [("batches", c_uint64), ("forcing_calls", c_uint64),
                ("moment_evals", c_uint64), ("pair_evals", c_uint64),
                ("hist_evals", c_uint64), ("over_bound", c_uint64),
                ("flow_touches", c_uint64), ("flow_flushes", c_uint64),
                ("cell_fallbacks", c_uint64), ("cell_updates", c_uint64),
                ("cell_bytes", c_uint64), ("cell_fallback", c_int),
                ("cell_builds", c_uint64)]


class dsmc_stability(Structure):
    _fields_ = [("verdict", c_int), ("runaway", c_int), ("samples", c_size_t),
                ("window", c_double), ("change", c_double),
                ("change_err", c_double), ("rate", c_double),
                ("rate_early", c_double), ("rate_late", c_double)]


class dsmc_theory_tail(Structure):
    _fields_ = [("b", c_double), ("stability", c_int), ("regime", c_int),
                ("beta_b", c_double), ("beta", c_double), ("b_prime", c_double),
                ("beta_prime_zero", c_int), ("chi", c_double), ("chi_seed", c_double)]


class dsmc_theory_root(Structure):
    _fields_ = [("s", c_double), ("a", c_double), ("residual", c_double),
                ("lo", c_double), ("hi", c_double), ("evaluations", c_int),
                ("why", c_int)]


class dsmc_theory_maxwell(Structure):
    _fields_ = [("lambda2", c_double), ("A", c_double), ("B", c_double),
                ("R_wn", c_double), ("a2_wn", c_double), ("hcs_finite", c_int),
                ("R_hcs", c_double), ("a2_hcs", c_double)]


class dsmc_run_cost(Structure):
    _fields_ = [("collisions", c_double), ("candidates", c_double),
                ("forcing_substeps", c_double), ("rows", c_double), ("bytes", c_double),
                ("cpu_seconds", c_double), ("forcing_updates", c_double),
                ("cell_bytes", c_double), ("cell_updates", c_double),
                ("pair_selection", c_int), ("memory_bytes", c_double)]


class dsmc_theory_cooling(Structure):
    _fields_ = [("rate0", c_double), ("t0", c_double), ("exponent", c_double),
                ("per_collision", c_double)]


class dsmc_model(Structure):
    _fields_ = [("dim", c_int), ("particles", c_size_t), ("kernel", c_char_p),
                ("alpha", c_double), ("nu", c_double), ("sigma", c_double),
                ("gcut", c_double), ("forcings", c_size_t)]


class dsmc_weights_info(Structure):
    _fields_ = [("particles", c_size_t), ("cap", c_size_t), ("most", c_size_t),
                ("total_weight", c_double), ("collisions", c_uint64), ("splits", c_uint64),
                ("copies", c_uint64), ("reductions", c_uint64), ("merge_groups", c_uint64),
                ("merged", c_double), ("bytes", c_double)]


# ---- status codes and enums ------------------------------------------------
OK, EINVAL, ENOMEM, ESCENE, ERANGE, ENOPLUGIN, EABI, EIO, ENUMERIC, EVERSION, \
    EUNSTABLE, EINTERRUPTED, ESTALLED = 0, -1, -2, -3, -4, -5, -6, -7, -8, -9, -10, -11, -12
STABILITY_VERDICTS = {0: "undetermined", 1: "steady", 2: "cooling", 3: "heating"}
LOOPS = {0: "uniform", 1: "speed classes", 2: "velocity cells", 3: "kernel"}
THEORY_METHODS = {0: "zero", 1: "closed form", 2: "Gauss sum", 3: "GSL 2F1",
                  4: "quadrature"}
THEORY_STABILITY = {-1: "unstable", 0: "marginal", 1: "stable"}
THEORY_REGIMES = {-1: "sigma<1", 0: "sigma=1", 1: "sigma>1"}
ROOT_FOUND = 0
THEORY_MARGINAL_TOL = 1e-12
THEORY_SIGMA1_TOL = 1e-12
THEORY_S_MAX = 1e6
MONITOR_SAMPLES = 512

# ---- prototypes --------------------------------------------------------------
P = c_void_p  # opaque handles (dsmc_scene *, dsmc_sim *, dsmc_hist *)
d, i, z, s = c_double, c_int, c_size_t, c_char_p
pd = POINTER(c_double)
PROGRESS_FN = ctypes.CFUNCTYPE(None, c_double, POINTER(dsmc_state), c_void_p)


class dsmc_run_options(Structure):
    # stop: const volatile sig_atomic_t *, an int on the platforms libdsmc builds on
    _fields_ = [("struct_size", c_size_t), ("progress", PROGRESS_FN), ("user_data", c_void_p),
                ("stop", POINTER(c_int)), ("force", c_int), ("command", c_char_p)]


_PROTOTYPES = {
    # name: (restype, argtypes)
    "dsmc_version": (i, []),
    "dsmc_version_string": (s, []),
    "dsmc_strerror": (s, [i]),
    "dsmc_scene_new": (i, [POINTER(P)]),
    "dsmc_scene_load_file": (i, [P, s]),
    "dsmc_scene_load_string": (i, [P, s, s]),
    "dsmc_scene_set": (i, [P, s, s, s]),
    "dsmc_scene_set_override": (i, [P, s]),
    "dsmc_scene_validate": (i, [P]),
    "dsmc_scene_errmsg": (s, [P]),
    "dsmc_scene_free": (None, [P]),
    "dsmc_scene_format": (i, [P, POINTER(c_void_p)]),
    "dsmc_scene_kernel_info_sized": (i, [P, POINTER(dsmc_model), z]),
    "dsmc_sim_kernel_info_sized": (i, [P, POINTER(dsmc_model), z]),
    "dsmc_scene_get": (s, [P, s, s]),
    "dsmc_scene_plugin_count": (z, [P, s]),
    "dsmc_scene_plugin_name": (s, [P, s, z]),
    "dsmc_scene_plugin_param": (i, [P, s, z, s, pd]),
    "dsmc_sim_create": (i, [P, POINTER(P)]),
    "dsmc_sim_free": (None, [P]),
    "dsmc_sim_errmsg": (s, [P]),
    "dsmc_sim_step": (i, [P, d]),
    "dsmc_sim_step_collisions": (i, [P, d]),
    "dsmc_sim_set_threads": (i, [P, i]),
    "dsmc_sim_threads": (i, [P]),
    "dsmc_sim_state_sized": (i, [P, POINTER(dsmc_state), z]),
    "dsmc_sim_work_sized": (i, [P, POINTER(dsmc_work), z]),
    "dsmc_sim_moments": (i, [P, pd, z, pd]),
    "dsmc_sim_a2": (i, [P, pd]),
    "dsmc_sim_pair_moments": (i, [P, pd, z, z, pd, pd]),
    "dsmc_sim_velocities": (i, [P, pd, z]),
    "dsmc_sim_set_velocities": (i, [P, pd, z]),
    "dsmc_sim_scaled_velocities": (i, [P, pd, z]),
    "dsmc_sim_velocities_internal": (i, [P, pd, z, pd]),
    "dsmc_sim_set_velocities_internal": (i, [P, pd, z, d]),
    "dsmc_sim_snapshot": (i, [P, s]),
    "dsmc_sim_restore": (i, [s, POINTER(P), ctypes.c_char_p, z]),
    "dsmc_hist_new": (i, [i, d, d, i, POINTER(P)]),
    "dsmc_hist_free": (None, [P]),
    "dsmc_hist_accumulate": (i, [P, P]),
    "dsmc_hist_bins": (z, [P]),
    "dsmc_hist_bin": (i, [P, z, pd, pd, pd, pd, pd]),
    "dsmc_hist_snapshots": (d, [P]),
    "dsmc_sim_run": (i, [P, s, PROGRESS_FN, c_void_p]),
    "dsmc_sim_run_with": (i, [P, s, POINTER(dsmc_run_options)]),
    "dsmc_run_resume": (i, [s, POINTER(dsmc_run_options), POINTER(P), ctypes.c_char_p, z]),
    "dsmc_sim_run_cost_sized": (i, [P, POINTER(dsmc_run_cost), z]),
    "dsmc_run_cost_format": (s, [POINTER(dsmc_run_cost), ctypes.c_char_p, z]),
    "dsmc_log_format": (s, [d, ctypes.c_char_p, z]),
    "dsmc_plugins_list": (i, [c_void_p]),
    "dsmc_plugin_help": (i, [s, c_void_p, ctypes.c_char_p, z]),
    "dsmc_sim_stability_sized": (i, [P, POINTER(dsmc_stability), z]),
    "dsmc_stability_format": (s, [POINTER(dsmc_stability), ctypes.c_char_p, z]),
    # theory
    "dsmc_theory_check_model": (i, [i, d, d]),
    "dsmc_theory_beta": (i, [i, d, pd]),
    "dsmc_theory_lambda2": (i, [i, d, d, pd]),
    "dsmc_theory_lambda": (i, [i, d, d, d, pd]),
    "dsmc_theory_lambda_ex": (i, [i, d, d, d, pd, POINTER(c_int)]),
    "dsmc_theory_lambda_quad": (i, [i, d, d, d, pd, pd]),
    "dsmc_theory_b_wn": (i, [d, pd]),
    "dsmc_theory_b_nf": (i, [d, d, pd]),
    "dsmc_theory_classify": (i, [d, POINTER(c_int)]),
    "dsmc_theory_tail_wn": (i, [i, d, d, d, d, POINTER(dsmc_theory_tail)]),
    "dsmc_theory_tail_nf": (i, [i, d, d, d, d, d, d, POINTER(dsmc_theory_tail)]),
    "dsmc_theory_chi_wn": (i, [i, d, d, pd]),
    "dsmc_theory_chi_wn_seed": (i, [i, d, d, pd]),
    "dsmc_theory_chi_wn_alt": (i, [i, d, d, pd]),
    "dsmc_theory_k_sigma": (i, [i, d, d, d, pd]),
    "dsmc_theory_terms_wn": (i, [POINTER(dsmc_theory_tail), i, d, d, z, pd, pd, POINTER(z), pd]),
    "dsmc_theory_terms_nf": (i, [POINTER(dsmc_theory_tail), i, d, d, d, z, pd, pd, POINTER(z),
                                 pd]),
    "dsmc_theory_sonine_a2_cooling": (i, [i, d, pd]),
    "dsmc_theory_sonine_a2_wn": (i, [i, d, pd]),
    "dsmc_theory_te_wn": (i, [i, d, d, d, pd]),
    "dsmc_theory_te_nf": (i, [i, d, d, d, d, pd]),
    "dsmc_theory_root_wn": (i, [i, d, d, POINTER(dsmc_theory_root)]),
    "dsmc_theory_root_nf": (i, [i, d, d, d, d, POINTER(dsmc_theory_root)]),
    "dsmc_theory_root_source": (i, [i, d, d, d, POINTER(dsmc_theory_root)]),
    "dsmc_theory_root_reason": (s, [i]),
    "dsmc_theory_maxwell_moments": (i, [i, d, d, POINTER(dsmc_theory_maxwell)]),
    "dsmc_theory_maxwell_c_moment": (i, [i, d, pd]),
    "dsmc_theory_maxwell_g_moment": (i, [i, d, pd]),
    "dsmc_theory_haff": (i, [i, d, d, d, d, d, d, POINTER(dsmc_theory_cooling)]),
    "dsmc_theory_wn_temperature": (i, [i, d, d, d, d, d, pd]),
    "dsmc_sim_weights_info_sized": (i, [P, POINTER(dsmc_weights_info), z]),
    "dsmc_sim_weighted_particles": (i, [P, pd, pd, z, POINTER(c_size_t)]),
}
# Functions that a newer libdsmc has and an older one of the same major
# version lacks: bound if present (see has() and need()).
_OPTIONAL = {"dsmc_sim_set_threads", "dsmc_sim_threads", "dsmc_sim_scaled_velocities", "dsmc_scene_format", "dsmc_scene_kernel_info_sized",
             "dsmc_sim_kernel_info_sized", "dsmc_sim_snapshot", "dsmc_sim_restore",
             "dsmc_sim_run_with", "dsmc_run_resume", "dsmc_sim_run_cost_sized",
             "dsmc_run_cost_format", "dsmc_log_format", "dsmc_sim_velocities_internal",
             "dsmc_sim_set_velocities_internal", "dsmc_theory_maxwell_c_moment",
             "dsmc_theory_maxwell_g_moment", "dsmc_theory_haff", "dsmc_theory_wn_temperature",
             "dsmc_theory_terms_wn", "dsmc_theory_terms_nf",
             "dsmc_sim_weights_info_sized", "dsmc_sim_weighted_particles"}

for _name, (_res, _args) in _PROTOTYPES.items():
    try:
        _f = getattr(lib, _name)
    except AttributeError:
        if _name in _OPTIONAL:
            continue
        raise ImportError("dsmc: %s lacks %s (libdsmc too old for this package?)"
                          % (LIBRARY_PATH, _name))
    _f.restype = _res
    _f.argtypes = _args
del _name, _res, _args, _f


def has(name):
    """True if the loaded libdsmc exports the C function `name`."""
    return name in _PROTOTYPES and hasattr(lib, name)


def _sized(name):
    """f(handle, struct_ref) over NAME_sized(handle, ref, sizeof mirror): the
    library writes at most the mirror's size, so a library whose struct has
    grown fields at the end never writes past it (dsmc.h's macros do the
    same for C callers)."""
    fn = getattr(lib, name + "_sized")
    return lambda h, ref: fn(h, ref, ctypes.sizeof(ref._obj))


sim_state = _sized("dsmc_sim_state")
sim_work = _sized("dsmc_sim_work")
sim_stability = _sized("dsmc_sim_stability")
# In older libdsmc, dsmc_sim_velocities gave scaled c = v / v0; since
# dsmc_sim_scaled_velocities exists it gives physical v, like the setter.
VELOCITIES_ARE_PHYSICAL = has("dsmc_sim_scaled_velocities")


def need(name):
    """The C function `name`, or NotImplementedError naming it when the
    loaded libdsmc predates it."""
    if not has(name):
        raise NotImplementedError("%s has no %s (a newer libdsmc has it)" % (LIBRARY_PATH, name))
    return getattr(lib, name)


def text(b):
    """C string (bytes or None) -> str or None."""
    return None if b is None else b.decode("utf-8", "replace")


def cstr(x, what):
    """Python text -> bytes for a const char * argument; refuses NUL bytes."""
    if isinstance(x, bytes):
        b = x
    elif isinstance(x, str):
        b = x.encode("utf-8")
    elif isinstance(x, os.PathLike):
        b = os.fsencode(x)
    else:
        raise TypeError("%s must be a string, not %s" % (what, type(x).__name__))
    if b"\0" in b:
        raise ValueError("%s contains a NUL character" % what)
    return b


# ---- the C library's stdio, to capture output written to a FILE * ----------
libc = ctypes.CDLL(None)
libc.open_memstream.restype = c_void_p
libc.open_memstream.argtypes = [POINTER(c_void_p), POINTER(c_size_t)]
libc.fclose.restype = c_int
libc.fclose.argtypes = [c_void_p]
libc.free.restype = None
libc.free.argtypes = [c_void_p]


def take_string(ptr):
    """A char * the caller must free(): its text, then freed."""
    try:
        return ctypes.string_at(ptr).decode("utf-8", "replace")
    finally:
        libc.free(ptr)


def capture(write):
    """Calls write(FILE *) on an in-memory stream; returns what it wrote and
    the status write() returned."""
    buf, size = c_void_p(), c_size_t()
    fp = libc.open_memstream(ctypes.byref(buf), ctypes.byref(size))
    if not fp:
        raise MemoryError("open_memstream failed")
    try:
        status = write(fp)
    finally:
        libc.fclose(fp)
        out = ctypes.string_at(buf, size.value) if buf else b""
        libc.free(buf)
    return out.decode("utf-8", "replace"), status
