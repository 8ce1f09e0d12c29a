"""The plugins libdsmc can find (preloaded, $DSMC_PLUGIN_PATH, the installed
plugin directory), with their parameter tables.  The C API gives these as
text (dsmc_plugins_list, dsmc_plugin_help); this module parses that text."""
import ctypes
import dataclasses
import re

from . import _capi
from .errors import error

lib = _capi.lib

# "name (kind): summary" then "    param  default  [min, max]  help"
_HEAD = re.compile(r"^(\w+) \((kernel|forcing)\): (.*)$")
_PARAM = re.compile(r"^    (\S+)\s+(\S+)\s+\[([^,\]]+), ([^\]]+)\]  (.*)$")


@dataclasses.dataclass(frozen=True)
class Param:
    """One parameter: default is None when the plugin leaves it unset."""
    name: str
    default: object
    min: float
    max: float
    help: str


@dataclasses.dataclass(frozen=True)
class Plugin:
    name: str
    kind: str
    summary: str
    params: tuple

    def param(self, name):
        for p in self.params:
            if p.name == name:
                return p
        raise KeyError("plugin '%s' has no parameter '%s'" % (self.name, name))


def _number(text):
    return float(text)  # %g output: inf, -inf, nan and exponents all parse


def parse(text):
    """The plugin listing's text -> list of Plugin."""
    out, cur, params = [], None, []
    for line in text.splitlines():
        m = _HEAD.match(line)
        if m:
            if cur:
                out.append(Plugin(*cur, tuple(params)))
            cur, params = m.groups(), []
            continue
        m = _PARAM.match(line)
        if m and cur:
            name, default, lo, hi, help_ = m.groups()
            params.append(Param(name, None if default == "(unset)" else _number(default),
                                _number(lo), _number(hi), help_))
        elif line.strip():
            raise error(_capi.EABI, "cannot parse the plugin listing line %r" % line)
    if cur:
        out.append(Plugin(*cur, tuple(params)))
    return out


def plugins():
    """Every plugin libdsmc finds, in search order, as a list of Plugin."""
    text, st = _capi.capture(lambda fp: lib.dsmc_plugins_list(fp))
    if st:
        raise error(st, "plugins: " + _capi.text(lib.dsmc_strerror(st)))
    return parse(text)


def plugin(name):
    """One plugin by name; PluginError (or ABIError) with the loader's message
    when it cannot be found or opened."""
    err = ctypes.create_string_buffer(1024)
    b = _capi.cstr(name, "plugin name")
    text, st = _capi.capture(lambda fp: lib.dsmc_plugin_help(b, fp, err, len(err)))
    if st:
        raise error(st, _capi.text(err.value) or _capi.text(lib.dsmc_strerror(st)))
    found = parse(text)
    return found[0]


