"""Simulations: step, observe (numpy arrays), run a whole scene."""
import ctypes
import dataclasses
import numbers
import os

import numpy as np

from . import _capi
from ._handle import Handle
from .errors import Messages, error, strerror
from .hist import Histogram
from .scene import as_scene

lib = _capi.lib
_PD = ctypes.POINTER(ctypes.c_double)


def _ptr(a):
    return a.ctypes.data_as(_PD)


def real_array(x, what):
    """x as a C-contiguous float64 array (a copy only when needed); a complex
    array is refused (TypeError), never cast, and text is refused (ValueError)."""
    a = np.asarray(x)
    if a.dtype.kind == "c" or (a.dtype.kind == "O" and any(isinstance(v, complex)
                                                           for v in a.ravel())):
        raise TypeError("%s must be real; a complex array is refused (its imaginary part "
                        "would be dropped)" % what)
    if a.dtype.kind not in "iufO":
        raise ValueError("%s must be real numbers, not %s" % (what, a.dtype))
    return np.asarray(a, dtype=np.float64, order="C")


def _exponents(s, dim):
    """Exponents as a contiguous float64 array; each must be > -d."""
    arr = np.array(real_array(s, "moment exponents"), dtype=np.float64, order="C")  # a copy
    if not np.all(arr > -dim):  # also catches NaN
        bad = arr[~(arr > -dim)].ravel()[0]
        raise _range("moment exponent s = %r must exceed -d = %d" % (float(bad), -dim))
    return arr


def _range(msg):
    return error(_capi.ERANGE, msg)


def _number(x, what):
    if isinstance(x, (bool, np.bool_)) or not isinstance(x, numbers.Real):
        raise TypeError("%s must be a real number, not %s" % (what, type(x).__name__))
    return float(x)


@dataclasses.dataclass(frozen=True)
class State:
    """dsmc_state: physical time and temperature (also as logarithms),
    collisions per particle, counters and energy budget per particle."""
    dim: int
    particles: int
    time: float
    log_time: float
    collisions: float
    temperature: float
    log_v0: float
    candidates: float
    accepted: float
    energy_lost: float
    energy_injected: float

    @classmethod
    def _from_c(cls, st):
        return cls(**{f.name: getattr(st, f.name) for f in dataclasses.fields(cls)})


@dataclasses.dataclass(frozen=True)
class Work:
    """dsmc_work: how much each part of the pipeline has done."""
    batches: int
    forcing_calls: int
    moment_evals: int
    pair_evals: int
    hist_evals: int
    over_bound: int    # candidates whose rate exceeded their bound (0 unless a defect)
    flow_touches: int  # exact Brownian flow: rows brought up to date by the loop
    flow_flushes: int  # exact Brownian flow: passes that brought everyone up to date
    cell_fallbacks: int  # velocity cells: batches the uniform loop ran instead
    cell_updates: int    # velocity cells: table refilings by collisions
    cell_bytes: int      # velocity cells: bytes of the tables when last built
    cell_fallback: int   # 0 cells used (or not wanted), 1 over run.cell_memory, 2 no memory,
                         # 3 kernel.gcut needs more cell levels than the keys hold
    cell_builds: int     # velocity cells: times the tables were built


@dataclasses.dataclass(frozen=True)
class Model:
    """dsmc_model: what a sim (or a validated scene) simulates, with the
    kernel's law g^nu |g_hat.n|^sigma as the kernel plugin states it."""
    dim: int
    particles: int
    kernel: str
    alpha: float
    nu: float
    sigma: float
    gcut: float
    forcings: int


def model_from(fn, handle, call):
    """Reads a dsmc_model through fn(handle, ref, size) with call() reporting errors."""
    m = _capi.dsmc_model()
    call(lambda: fn(handle, ctypes.byref(m), ctypes.sizeof(m)))
    return Model(**{f.name: (_capi.text(m.kernel) if f.name == "kernel" else getattr(m, f.name))
                    for f in dataclasses.fields(Model)})


@dataclasses.dataclass(frozen=True)
class WeightsInfo:
    """dsmc_weights_info: what the weighted-particle mode ([weights]) holds
    and has done."""
    particles: int     # weighted particles now
    cap: int           # weights.particles
    most: int          # the largest count reached
    total_weight: float
    collisions: int    # accepted collisions (each moves min(w_i, w_j))
    splits: int        # particles split toward the target weight
    copies: int        # particles the splits added
    reductions: int    # reductions run (the count passed the cap)
    merge_groups: int  # groups merged into two
    merged: float      # particles the reductions removed
    bytes: float       # memory of the weighted arrays


@dataclasses.dataclass(frozen=True)
class Stability:
    """dsmc_stability: the stability monitor's verdict ('steady', 'cooling',
    'heating', 'undetermined') and its fit; `summary` is the library's line."""
    verdict: str
    runaway: bool
    samples: int
    window: float
    change: float
    change_err: float
    rate: float
    rate_early: float
    rate_late: float
    summary: str


class Sim(Handle):
    """A simulation created from a scene (a dsmc.Scene, a dict of sections
    or a scene file path).  The scene may be closed afterwards.  Use as a
    context manager, or call close(), to free the C sim at a known point."""

    _kind = "sim"
    _free = staticmethod(lib.dsmc_sim_free)

    def __init__(self, scene):
        sc, owned = as_scene(scene)
        try:
            p = ctypes.c_void_p()
            h = sc._handle()
            sc._msg.call("create", lambda: lib.dsmc_sim_create(h, ctypes.byref(p)), scene=True)
            self._adopt(p, int(float(sc.get("observe", "pairs", "100000"))))
        finally:
            if owned:
                sc.close()

    def _adopt(self, ptr, pairs):
        self._ptr = ptr
        self._pairs = pairs
        self._msg = Messages(lambda: _capi.text(lib.dsmc_sim_errmsg(self._ptr)))
        st = self._state()
        self.dim, self.particles = st.dim, st.particles

    # ---- snapshots ----
    def snapshot(self, path):
        """Writes the whole state of the sim to a file (dsmc_sim_snapshot):
        Sim.restore(path) continues it exactly as this sim would continue."""
        fn = _capi.need("dsmc_sim_snapshot")
        self._call("snapshot", fn, _capi.cstr(os.fspath(path), "path"))

    @classmethod
    def restore(cls, path, pairs=100000):
        """A sim rebuilt from a snapshot file (dsmc_sim_restore); pairs is the
        default of pair_moments() (the file does not keep [observe])."""
        fn = _capi.need("dsmc_sim_restore")
        err = ctypes.create_string_buffer(1024)
        p = ctypes.c_void_p()
        st = fn(_capi.cstr(os.fspath(path), "path"), ctypes.byref(p), err, len(err))
        if st or not p:
            raise error(st or _capi.ENOMEM, _capi.text(err.value)
                        or "restore %s: %s" % (os.fspath(path), strerror(st)))
        sim = cls.__new__(cls)
        sim._adopt(p, pairs)
        return sim

    def _call(self, what, fn, *args):
        h = self._handle()
        return self._msg.call(what, lambda: fn(h, *args))

    # ---- stepping ----
    def step(self, duration):
        """Advances by a physical duration; returns the new state."""
        self._call("step", lib.dsmc_sim_step, _number(duration, "duration"))
        return self.state

    def step_collisions(self, per_particle):
        """Advances by this many collisions per particle; returns the new state."""
        self._call("step_collisions", lib.dsmc_sim_step_collisions,
                   _number(per_particle, "per_particle"))
        return self.state

    @property
    def threads(self):
        """The threads that run the sim (the scene's system.threads, or set)."""
        return _capi.need("dsmc_sim_threads")(self._handle())

    @threads.setter
    def threads(self, count):
        """Runs the sim on `count` threads (0: every core); the output is the
        same bytes for any count.  Above 1 the scene must draw counter-based
        numbers (system.numbers = counter, or system.threads given), else
        InvalidArgument."""
        if isinstance(count, bool) or not isinstance(count, int):
            raise TypeError("threads must be an integer, not %r" % (count,))
        self._call("set_threads", _capi.need("dsmc_sim_set_threads"), count)

    def run(self, outdir=None, progress=None, force=False):
        """Runs the scene's [run] and [observe] sections (dsmc_sim_run_with).

        With outdir, writes the TSV files there and returns the final State.
        Without, runs into a temporary folder and returns its dsmc.Run
        (dsmc.read_run: arrays of the time series and histogram, run.tsv,
        the effective scene); the folder is removed.  progress(fraction,
        state) is called after each observation.  Ctrl-C (any exception a
        signal handler raises) and an exception from progress stop the run at
        its next collision batch or splitting step, with the rows so far
        written and status "interrupted" in run.tsv; the exception is then
        raised.  force=True runs past the cost limits."""
        from . import running
        return running.run(self, outdir, progress, force)

    def run_cost(self):
        """The library's estimate of what run() will take (dsmc_sim_run_cost):
        a RunCost with CPU seconds, collisions, rows, bytes and a summary."""
        from . import running
        return running.cost(self)

    # ---- observing ----
    def _state(self):
        st = _capi.dsmc_state()
        self._call("state", _capi.sim_state, ctypes.byref(st))
        return st

    @property
    def state(self):
        return State._from_c(self._state())

    @property
    def model(self):
        """The Model this sim simulates (needs a libdsmc with dsmc_sim_kernel_info)."""
        fn = _capi.need("dsmc_sim_kernel_info_sized")
        h = self._handle()
        return model_from(fn, h, lambda f: self._msg.call("kernel_info", f))

    @property
    def work(self):
        w = _capi.dsmc_work()
        self._call("work", _capi.sim_work, ctypes.byref(w))
        return Work(**{f.name: getattr(w, f.name) for f in dataclasses.fields(Work)})

    def moments(self, s):
        """Scaled moments <c^s>, c = v/v0, for each exponent in s (any shape;
        a scalar gives a float).  Each s must exceed -d."""
        arr = _exponents(s, self.dim)
        out = np.empty_like(arr)
        self._call("moments", lib.dsmc_sim_moments, _ptr(arr), arr.size, _ptr(out))
        return float(out) if out.ndim == 0 else out

    def a2(self):
        """Sonine coefficient a2 = d/(d+2) <c^4>/<c^2>^2 - 1."""
        out = ctypes.c_double()
        self._call("a2", lib.dsmc_sim_a2, ctypes.byref(out))
        return out.value

    def pair_moments(self, s, pairs=None):
        """Pair moments <<g^s>> of scaled relative speeds from `pairs` random
        pairs (default: the scene's observe.pairs): returns (values, errors),
        the standard errors in the second array, both shaped like s."""
        arr = _exponents(s, self.dim)
        if pairs is None:
            pairs = self._pairs
        if isinstance(pairs, bool) or not isinstance(pairs, numbers.Integral):
            raise TypeError("pairs must be an integer")
        if not 2 <= pairs < 2**63:
            raise error(_capi.EINVAL, "pair_moments: pairs = %d must be >= 2" % pairs)
        out, err = np.empty_like(arr), np.empty_like(arr)
        self._call("pair_moments", lib.dsmc_sim_pair_moments, _ptr(arr), arr.size, int(pairs),
                   _ptr(out), _ptr(err))
        if out.ndim == 0:
            return float(out), float(err)
        return out, err

    def _out_array(self, out):
        shape = (self.particles, self.dim)
        if out is None:
            return np.empty(shape)
        if not (isinstance(out, np.ndarray) and out.dtype == np.float64
                and out.shape == shape and out.flags.c_contiguous and out.flags.writeable):
            raise ValueError("out must be a writeable C-contiguous float64 array of shape %s"
                             % (shape,))
        return out

    def velocities(self, out=None):
        """The physical velocities v_i (the unit of set_velocities and of the
        initial thermal speed) as an (N, d) float64 array: a new copy, or
        written into `out` (C-contiguous float64, shape (N, d))."""
        out = self._out_array(out)
        self._call("velocities", lib.dsmc_sim_velocities, _ptr(out), out.size)
        if not _capi.VELOCITIES_ARE_PHYSICAL:  # an older libdsmc gives c = v / v0
            out *= np.exp(self._state().log_v0)
        return out

    def scaled_velocities(self, out=None):
        """The scaled velocities c_i = v_i / v0, <c^2> = d/2 (the variable of
        f(c) and of the moments), as an (N, d) float64 array or into `out`."""
        out = self._out_array(out)
        if _capi.VELOCITIES_ARE_PHYSICAL:
            self._call("scaled_velocities", lib.dsmc_sim_scaled_velocities, _ptr(out), out.size)
        else:
            self._call("velocities", lib.dsmc_sim_velocities, _ptr(out), out.size)
        return out

    def _in_array(self, v):
        arr = real_array(v, "velocities")
        shape = (self.particles, self.dim)
        if arr.shape != shape and not (self.dim == 1 and arr.shape == shape[:1]):
            raise ValueError("velocities must have shape %s, not %s" % (shape, arr.shape))
        return arr

    def set_velocities(self, v):
        """Replaces the velocities by v, shape (N, d), real, in physical units;
        the library removes the total momentum."""
        arr = self._in_array(v)
        self._call("set_velocities", lib.dsmc_sim_set_velocities, _ptr(arr), arr.size)

    def velocities_internal(self, out=None):
        """The sim's own form of the velocities, (u, log_scale) with physical
        v = exp(log_scale) u: holds any state of any run, also when v itself
        over- or underflows a double (very long free cooling)."""
        fn = _capi.need("dsmc_sim_velocities_internal")
        out = self._out_array(out)
        scale = ctypes.c_double()
        self._call("velocities_internal", fn, _ptr(out), out.size, ctypes.byref(scale))
        return out, scale.value

    def set_velocities_internal(self, u, log_scale):
        """Replaces the velocities by v = exp(log_scale) u (u shaped (N, d))."""
        fn = _capi.need("dsmc_sim_set_velocities_internal")
        arr = self._in_array(u)
        self._call("set_velocities_internal", fn, _ptr(arr), arr.size,
                   _number(log_scale, "log_scale"))

    @property
    def weights_info(self):
        """WeightsInfo of a weighted sim (its scene has [weights]); a plain sim
        raises dsmc.Error (EINVAL)."""
        fn = _capi.need("dsmc_sim_weights_info_sized")
        w = _capi.dsmc_weights_info()
        self._call("weights_info", fn, ctypes.byref(w), ctypes.sizeof(w))
        return WeightsInfo(**{f.name: getattr(w, f.name) for f in dataclasses.fields(WeightsInfo)})

    def weighted_particles(self):
        """A weighted sim's particles as (c, w): the scaled velocities
        c = v / v0, shape (n, d), and the weights, shape (n,), summing to 1
        (n changes as the sim runs; the moments are sum w c^s)."""
        fn = _capi.need("dsmc_sim_weighted_particles")
        n = ctypes.c_size_t()
        self._call("weighted_particles", fn, None, None, 0, ctypes.byref(n))
        c, w = np.empty((n.value, self.dim)), np.empty(n.value)
        self._call("weighted_particles", fn, _ptr(c), _ptr(w), n.value, ctypes.byref(n))
        return c, w

    def histogram(self, cmin=1e-3, cmax=100.0, bins=None, bins_per_decade=None):
        """A Histogram holding one snapshot of this sim's scaled speeds: `bins`
        bins in all on [cmin, cmax] (numpy's convention), or bins_per_decade
        (the library's; the default is 20 per decade)."""
        return Histogram(self.dim, cmin, cmax, bins, bins_per_decade).accumulate(self)

    def stability(self):
        """The stability monitor's verdict on the run so far."""
        s = _capi.dsmc_stability()
        self._call("stability", _capi.sim_stability, ctypes.byref(s))
        buf = ctypes.create_string_buffer(256)
        summary = _capi.text(lib.dsmc_stability_format(ctypes.byref(s), buf, len(buf)))
        return Stability(verdict=_capi.STABILITY_VERDICTS.get(s.verdict, str(s.verdict)),
                         runaway=bool(s.runaway), samples=s.samples, window=s.window,
                         change=s.change, change_err=s.change_err, rate=s.rate,
                         rate_early=s.rate_early, rate_late=s.rate_late, summary=summary)

    @property
    def errmsg(self):
        return _capi.text(lib.dsmc_sim_errmsg(self._handle()))

    def __repr__(self):
        if not self._ptr:
            return "<dsmc.Sim (closed)>"
        st = self.state
        return "<dsmc.Sim d=%d N=%d collisions=%.6g t=%.6g>" % (
            st.dim, st.particles, st.collisions, st.time)
