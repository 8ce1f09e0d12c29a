AC_PREREQ([2.69])
dnl The version is kept here only: configure writes it into libdsmc/dsmc-version.h
dnl (dsmc.h's macros), libdsmc.pc and the installed man page.
AC_INIT([libdsmc], [0.1.0], [], [libdsmc])
AC_CONFIG_SRCDIR([libdsmc/dsmc.h])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIR([m4])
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

AC_CHECK_LIB([m], [pow])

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
