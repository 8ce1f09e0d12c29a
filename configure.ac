AC_PREREQ([2.69])
dnl The version is kept here only: configure writes it into libdsmc/dsmc-version.h
dnl (dsmc.h's macros), libdsmc.pc and the installed man page.
AC_INIT([libdsmc], [0.1.0], [], [libdsmc])
AC_CONFIG_SRCDIR([libdsmc/dsmc.h])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
dnl config.h: HAVE_MPI and the like, for the programs that include it (the
dnl ensemble driver); the library and its headers do not use it
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([foreign subdir-objects -Wall -Werror parallel-tests color-tests])
dnl one short line per build step ("CC libdsmc/scene.lo"): quickstart shows them
AM_SILENT_RULES([yes])
AM_PROG_AR
AC_PROG_CC
AC_REQUIRE_AUX_FILE([tap-driver.sh])
LT_INIT([dlopen])
LT_LIB_DLLOAD

dnl The system libltdl (Debian: libltdl-dev), not a bundled copy.
AC_CHECK_HEADER([ltdl.h], [], [AC_MSG_ERROR([ltdl.h not found: install libltdl-dev])])
AC_CHECK_LIB([ltdl], [lt_dlinit], [LTDL_LIBS=-lltdl],
             [AC_MSG_ERROR([libltdl not found: install libltdl-dev])])
AC_SUBST([LTDL_LIBS])

PKG_CHECK_MODULES([GSL], [gsl])
PKG_CHECK_MODULES([INIH], [inih])
dnl zlib: the CRC-32 of snapshot files
PKG_CHECK_MODULES([ZLIB], [zlib])

AC_CHECK_LIB([m], [pow])

dnl OpenMP (GCC's libgomp, which Debian's gcc brings) runs one sim on several
dnl threads ([system] threads); --disable-openmp builds without, and such a
dnl library refuses threads > 1
AC_OPENMP
AC_SUBST([OPENMP_CFLAGS])

dnl MPI for `dsmc ensemble`: on when found (pkg-config ompi-c, or mpicc's own
dnl flags), off with --without-mpi; without it the ensemble runs as one process.
AC_ARG_WITH([mpi],
  [AS_HELP_STRING([--without-mpi], [build `dsmc ensemble` without MPI (one process)])],
  [], [with_mpi=check])
have_mpi=no
AS_IF([test "x$with_mpi" != xno],
  [PKG_CHECK_MODULES([MPI], [ompi-c], [have_mpi=yes],
    [AC_PATH_PROG([MPICC], [mpicc])
     AS_IF([test -n "$MPICC"],
       [MPI_CFLAGS=`$MPICC --showme:compile 2>/dev/null`
        MPI_LIBS=`$MPICC --showme:link 2>/dev/null`
        AS_IF([test -n "$MPI_LIBS"], [have_mpi=yes])])])
   AS_IF([test "x$have_mpi" = xyes],
     [save_CFLAGS=$CFLAGS; save_LIBS=$LIBS
      CFLAGS="$CFLAGS $MPI_CFLAGS"; LIBS="$LIBS $MPI_LIBS"
      AC_LINK_IFELSE([AC_LANG_PROGRAM([[#include <mpi.h>]], [[MPI_Init(0, 0); MPI_Finalize();]])],
        [], [have_mpi=no])
      CFLAGS=$save_CFLAGS; LIBS=$save_LIBS])
   AS_IF([test "x$have_mpi" = xno && test "x$with_mpi" = xyes],
     [AC_MSG_ERROR([--with-mpi given but no working MPI found: install libopenmpi-dev])])])
AC_MSG_CHECKING([whether dsmc ensemble uses MPI])
AC_MSG_RESULT([$have_mpi])
AS_IF([test "x$have_mpi" = xyes],
  [AC_DEFINE([HAVE_MPI], [1], [Define to 1 to build dsmc ensemble on MPI.])
   AC_PATH_PROG([MPIRUN], [mpirun])],
  [MPI_CFLAGS=; MPI_LIBS=; MPIRUN=])
AC_SUBST([MPI_CFLAGS])
AC_SUBST([MPI_LIBS])
AC_SUBST([MPIRUN])
AM_CONDITIONAL([HAVE_MPI], [test "x$have_mpi" = xyes])

dnl Python bindings (python/dsmc).  Debian's /usr/bin/python3 sees
dnl python3-numpy; a python3 earlier on PATH (pyenv) may not, so unless
dnl PYTHON is given, take the first of these that imports numpy.
AS_IF([test -z "$PYTHON"],
  [for dsmc_python in /usr/bin/python3 python3; do
     AS_IF([$dsmc_python -c 'import numpy' >/dev/null 2>&1], [PYTHON=$dsmc_python; break])
   done])
AM_PATH_PYTHON([3.7], [], [:])
AM_CONDITIONAL([HAVE_PYTHON], [test "$PYTHON" != :])
dnl Debian's python (scheme posix_local) searches PREFIX/lib/pythonX.Y/dist-packages
dnl for /usr/local and /usr/lib/python3/dist-packages, not the site-packages
dnl automake picks; install where `import dsmc` will find the package.
AS_IF([test "$PYTHON" != : && $PYTHON -c 'import sys, sysconfig
sys.exit(sysconfig.get_default_scheme() != "posix_local")' >/dev/null 2>&1],
  [AS_CASE([$prefix],
    [/usr], [pythondir='${PYTHON_PREFIX}/lib/python3/dist-packages'],
    [pythondir="\${PYTHON_PREFIX}/lib/python$PYTHON_VERSION/dist-packages"])])
AC_MSG_CHECKING([whether $PYTHON imports numpy (needed by the Python package's tests)])
AS_IF([test "$PYTHON" != : && $PYTHON -c 'import numpy' >/dev/null 2>&1],
  [AC_MSG_RESULT([yes])],
  [AC_MSG_RESULT([no: the Python tests will be skipped])])

AC_ARG_ENABLE([sanitizers],
  [AS_HELP_STRING([--enable-sanitizers], [build with ASan and UBSan])],
  [SANITIZE_CFLAGS="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"],
  [SANITIZE_CFLAGS=])
AC_SUBST([SANITIZE_CFLAGS])

dnl The scene-parser fuzzer (tests/fuzz-scene.c) needs clang's libFuzzer; it is
dnl built only when $FUZZ_CC (default: clang) links -fsanitize=fuzzer.
AC_ARG_VAR([FUZZ_CC], [C compiler with libFuzzer for tests/fuzz-scene (default: clang)])
AS_IF([test -z "$FUZZ_CC"], [AC_CHECK_PROGS([FUZZ_CC], [clang clang-14])])
FUZZ_FLAGS="-g -O1 -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined"
AC_SUBST([FUZZ_FLAGS])
have_fuzzer=no
AS_IF([test -n "$FUZZ_CC"], [
  AC_MSG_CHECKING([whether $FUZZ_CC builds a libFuzzer target])
  cat >conftest-fuzz.c <<_ACEOF
#include <stddef.h>
#include <stdint.h>
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) { return (int)(size & 0) + (data ? 0 : 0); }
_ACEOF
  AS_IF([$FUZZ_CC $FUZZ_FLAGS conftest-fuzz.c -o conftest-fuzz >&AS_MESSAGE_LOG_FD 2>&1],
        [have_fuzzer=yes])
  rm -f conftest-fuzz.c conftest-fuzz
  AC_MSG_RESULT([$have_fuzzer])])
AM_CONDITIONAL([HAVE_FUZZER], [test "$have_fuzzer" = yes])

WARN_CFLAGS="-Wall -Wextra -Wno-unused-parameter"
AC_SUBST([WARN_CFLAGS])

dnl MAJOR.MINOR.PATCH of AC_INIT's version, for dsmc-version.h
AS_IF([! echo "$PACKAGE_VERSION" | grep -q '^[[0-9]]*\.[[0-9]]*\.[[0-9]]*$'],
      [AC_MSG_ERROR([version $PACKAGE_VERSION is not MAJOR.MINOR.PATCH])])
DSMC_VERSION_MAJOR=`echo "$PACKAGE_VERSION" | cut -d. -f1`
DSMC_VERSION_MINOR=`echo "$PACKAGE_VERSION" | cut -d. -f2`
DSMC_VERSION_PATCH=`echo "$PACKAGE_VERSION" | cut -d. -f3`
AC_SUBST([DSMC_VERSION_MAJOR])
AC_SUBST([DSMC_VERSION_MINOR])
AC_SUBST([DSMC_VERSION_PATCH])

AC_CONFIG_FILES([Makefile libdsmc.pc libdsmc/dsmc-version.h])
AC_OUTPUT
