#!/bin/sh
# The Python package (python/dsmc) against the library it binds: runs the
# unittest modules in tests/python and reports them as TAP.  Run by
# `make check` from the top build directory with DSMC_PLUGIN_PATH and
# PYTHON (the configured interpreter) set by the harness.
srcdir=$(cd "$(dirname "$0")/.." && pwd)
builddir=$PWD
lib=$builddir/libdsmc/.libs/libdsmc.so
PYTHON=${PYTHON:-/usr/bin/python3}
if [ "$PYTHON" = ":" ] || ! "$PYTHON" -c 'import numpy' >/dev/null 2>&1; then
  echo "1..0 # SKIP no Python 3 with numpy (configure with PYTHON=/usr/bin/python3)"
  exit 0
fi
if [ ! -f "$lib" ]; then
  echo "1..1"; echo "not ok 1 - $lib exists # build it with make"; exit 0
fi
# An ASan-instrumented library cannot be loaded into an uninstrumented python.
if ldd "$lib" 2>/dev/null | grep -q 'libasan'; then
  echo "1..0 # SKIP libdsmc is built with sanitizers; python cannot load it"
  exit 0
fi
DSMC_LIBRARY=$lib PYTHONPATH=$srcdir/python DSMC_SRCDIR=$srcdir DSMC_BUILDDIR=$builddir \
  MPLBACKEND=Agg PYTHONDONTWRITEBYTECODE=1 exec "$PYTHON" "$srcdir/tests/python/tap.py"
