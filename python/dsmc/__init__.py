"""dsmc: Python bindings of libdsmc, Direct Simulation Monte Carlo of
dissipative granular gases, over the public C API (ctypes) with numpy.

    import dsmc
    with dsmc.Sim(dsmc.Scene.from_file("scene.ini")) as sim:
        sim.step_collisions(10)
        print(sim.state.temperature, sim.a2(), sim.moments([1, 3, 4]))
        c = sim.velocities()            # (N, d) float64, scaled c = v / v0

    dsmc.theory.lambda_s(2, 1, np.linspace(0, 1, 11), 4)   # broadcasts

    run = dsmc.read_run("out/demo")     # a run's files as numpy arrays
    dsmc.plot_run("out/demo")           # f(c), f/f_M, local exponent, T(t): out/demo/plot.png
    python3 -m dsmc plot out/demo       # the same from the shell

See doc/python.md for the reference."""
from . import _capi, theory
from .errors import (ABIError, DsmcError, FileError, Interrupted, InvalidArgument,
                     NumericError, OutOfMemory, PluginError, RangeError, SceneError, SceneInvalidError,
                     SceneRangeError, Stalled, UnstableError, VersionError, strerror)
from .hist import Histogram
from .output import Run, read_run
from .plugins import Param, Plugin, plugin, plugins
from .running import RunCost, log_format, resume
from .scene import Scene
from .sim import Model, Sim, Stability, State, WeightsInfo, Work

OK, EINVAL, ENOMEM, ESCENE, ERANGE, ENOPLUGIN, EABI, EIO, ENUMERIC, EVERSION, EUNSTABLE, \
    EINTERRUPTED, ESTALLED = (_capi.OK, _capi.EINVAL, _capi.ENOMEM, _capi.ESCENE, _capi.ERANGE,
                              _capi.ENOPLUGIN, _capi.EABI, _capi.EIO, _capi.ENUMERIC,
                              _capi.EVERSION, _capi.EUNSTABLE, _capi.EINTERRUPTED,
                              _capi.ESTALLED)

#: Path of the libdsmc shared library in use.
library_path = _capi.LIBRARY_PATH


def version():
    """The run-time libdsmc version as a string, e.g. '0.1.0'."""
    return _capi.text(_capi.lib.dsmc_version_string())


__version__ = version()
if _capi.lib.dsmc_version() // 10000 != _capi.VERSION_MAJOR:
    raise ImportError("dsmc: this package binds libdsmc %d.x, but %s is libdsmc %s"
                      % (_capi.VERSION_MAJOR, library_path, __version__))



def plot_run(outdir, png=None):
    """Plots a run's output folder (see dsmc.plot.plot_run); needs matplotlib."""
    from .plot import plot_run as _plot_run
    return _plot_run(outdir, png)


__all__ = ["Scene", "Sim", "State", "Work", "WeightsInfo", "Model", "Stability", "Histogram", "Plugin", "Param",
           "Run", "RunCost", "read_run", "resume", "log_format", "plot_run",
           "plugins", "plugin", "theory", "version", "strerror", "DsmcError",
           "InvalidArgument", "OutOfMemory", "SceneError", "SceneRangeError",
           "SceneInvalidError", "RangeError", "PluginError", "ABIError", "FileError",
           "NumericError", "VersionError", "UnstableError", "Interrupted", "Stalled"]
