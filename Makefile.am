# libdsmc: one non-recursive Makefile (library, plugins, examples, tests).
ACLOCAL_AMFLAGS = -I m4
AM_CPPFLAGS = -I$(top_srcdir)/libdsmc -DDSMC_PLUGIN_DIR='"$(pkglibdir)"'
AM_CFLAGS = -std=gnu11 $(WARN_CFLAGS) $(GSL_CFLAGS) $(SANITIZE_CFLAGS)
AM_LDFLAGS = $(SANITIZE_CFLAGS)

# ---- the library ----
lib_LTLIBRARIES = libdsmc/libdsmc.la
include_HEADERS = libdsmc/dsmc.h libdsmc/dsmc-plugin.h libdsmc/dsmc-sdk.h libdsmc/dsmc-theory.h
libdsmc_libdsmc_la_SOURCES = \
	libdsmc/internal.h \
	libdsmc/store.h \
	libdsmc/store.c \
	libdsmc/collide.c \
	libdsmc/errors.c \
	libdsmc/rng.c \
	libdsmc/loader.c \
	libdsmc/scene.c \
	libdsmc/sim.c \
	libdsmc/flows.c \
	libdsmc/lazy-forcing.h \
	libdsmc/lazy-forcing.c \
	libdsmc/observe.c \
	libdsmc/hist.c \
	libdsmc/run.c \
	libdsmc/monitor.c \
	$(THEORY_SOURCES)
THEORY_SOURCES = libdsmc/theory.c libdsmc/theory-lambda.c libdsmc/theory-roots.c \
	libdsmc/theory-tails.c libdsmc/theory-maxwell.c libdsmc/theory-sonine.c
libdsmc_libdsmc_la_CFLAGS = $(AM_CFLAGS) $(INIH_CFLAGS)
libdsmc_libdsmc_la_LIBADD = $(GSL_LIBS) $(INIH_LIBS) $(LTDL_LIBS) -lm
# -version-info current:revision:age (libtool rules); only dsmc_* is exported
libdsmc_libdsmc_la_LDFLAGS = -version-info 0:0:0 -no-undefined \
	-export-symbols-regex '^dsmc_[a-z]'
pkgconfigdir = $(libdir)/pkgconfig
pkgconfig_DATA = libdsmc.pc

# ---- plugins: libtool modules, also preloadable ----
PLUGIN_LDFLAGS = -module -avoid-version -no-undefined $(AM_LDFLAGS)
PLUGIN_LIBS = $(GSL_LIBS) -lm
BUILTIN_PLUGINS = plugins/hard.la plugins/maxwell.la plugins/soft.la plugins/custom.la \
	plugins/wn.la plugins/nf.la plugins/gaussian.la plugins/source.la
pkglib_LTLIBRARIES = $(BUILTIN_PLUGINS)
plugins_hard_la_SOURCES = plugins/hard.c
plugins_hard_la_LDFLAGS = $(PLUGIN_LDFLAGS)
plugins_hard_la_LIBADD = $(PLUGIN_LIBS)
plugins_maxwell_la_SOURCES = plugins/maxwell.c
plugins_maxwell_la_LDFLAGS = $(PLUGIN_LDFLAGS)
plugins_maxwell_la_LIBADD = $(PLUGIN_LIBS)
plugins_soft_la_SOURCES = plugins/soft.c
plugins_soft_la_LDFLAGS = $(PLUGIN_LDFLAGS)
plugins_soft_la_LIBADD = $(PLUGIN_LIBS)
plugins_custom_la_SOURCES = plugins/custom.c
plugins_custom_la_LDFLAGS = $(PLUGIN_LDFLAGS)
plugins_custom_la_LIBADD = $(PLUGIN_LIBS)
plugins_wn_la_SOURCES = plugins/wn.c
plugins_wn_la_LDFLAGS = $(PLUGIN_LDFLAGS)
plugins_wn_la_LIBADD = $(PLUGIN_LIBS)
plugins_nf_la_SOURCES = plugins/nf.c
plugins_nf_la_LDFLAGS = $(PLUGIN_LDFLAGS)
plugins_nf_la_LIBADD = $(PLUGIN_LIBS)
plugins_gaussian_la_SOURCES = plugins/gaussian.c
plugins_gaussian_la_LDFLAGS = $(PLUGIN_LDFLAGS)
plugins_gaussian_la_LIBADD = $(PLUGIN_LIBS)
plugins_source_la_SOURCES = plugins/source.c
plugins_source_la_LDFLAGS = $(PLUGIN_LDFLAGS)
plugins_source_la_LIBADD = $(PLUGIN_LIBS)

# ---- the driver (built-in plugins preloaded) ----
bin_PROGRAMS = examples/dsmc
examples_dsmc_SOURCES = examples/dsmc.c examples/dsmc-theory.c examples/dsmc-theory-cmd.h \
	$(ENSEMBLE_SOURCES)
# dsmc ensemble (on MPI when configure found it)
ENSEMBLE_SOURCES = examples/dsmc-ensemble.c examples/dsmc-ensemble-cmd.h examples/ensemble.h \
	examples/ensemble-files.c examples/ensemble-merge.c examples/ensemble-schedule.c \
	examples/ensemble-sweep.c examples/ensemble-tsv.c
examples_dsmc_CFLAGS = $(AM_CFLAGS) $(MPI_CFLAGS)
examples_dsmc_LDADD = libdsmc/libdsmc.la $(LTDL_LIBS) $(GSL_LIBS) $(MPI_LIBS) -lm
examples_dsmc_LDFLAGS = $(AM_LDFLAGS) -dlpreopen plugins/hard.la -dlpreopen plugins/maxwell.la \
	-dlpreopen plugins/soft.la -dlpreopen plugins/custom.la \
	-dlpreopen plugins/wn.la -dlpreopen plugins/nf.la -dlpreopen plugins/gaussian.la \
	-dlpreopen plugins/source.la
EXTRA_examples_dsmc_DEPENDENCIES = $(BUILTIN_PLUGINS)
# the driver's man page (doc/ is distributed whole through EXTRA_DIST)
man_MANS = doc/dsmc.1

# an embedding host (not installed; tests/test-host.sh runs it)
noinst_PROGRAMS = examples/host
examples_host_SOURCES = examples/host.c

# the example scenes, installed for users to copy (examples/scenes is also
# distributed whole below, so a scene not yet listed here still ships)
scenesdir = $(pkgdatadir)/scenes
scenes_DATA = examples/scenes/demo-hcs-disks.ini examples/scenes/gaussian-maxwell-1d.ini \
	examples/scenes/nf-theta2-hard.ini examples/scenes/source-maxwell-1d.ini \
	examples/scenes/wn-hard-2d.ini examples/scenes/wn-maxwell-3d.ini

EXTRA_DIST = quickstart README.md doc examples/scenes examples/plot-demo.gp examples/figures \
	examples/accuracy-cost examples/campaigns \
	examples/plugin-template

# ---- tests (TAP) ----
LOG_DRIVER = env AM_TAP_AWK='$(AWK)' $(SHELL) $(top_srcdir)/build-aux/tap-driver.sh
AM_TESTS_ENVIRONMENT = \
	DSMC_PLUGIN_PATH='$(abs_top_builddir)/plugins:$(abs_top_builddir)/tests/plugins'; \
	export DSMC_PLUGIN_PATH; \
	DSMC_SCENES='$(abs_top_srcdir)/examples/scenes'; export DSMC_SCENES; \
	CC='$(CC)'; CXX='$(CXX)'; GSL_CFLAGS='$(GSL_CFLAGS)'; export CC CXX GSL_CFLAGS; \
	MPIRUN='$(MPIRUN)'; export MPIRUN; \
	PYTHON='$(PYTHON)'; export PYTHON;
# every test and benchmark program links the library
LDADD = libdsmc/libdsmc.la $(GSL_LIBS) -lm
DSMC_TESTS = \
	tests/test-collision-rule \
	$(CORE_TESTS) \
	$(FORCING_TESTS) \
	$(THEORY_TESTS)
THEORY_TESTS = tests/test-theory tests/test-theory-chi tests/test-theory-sonine
CORE_TESTS = tests/test-angular-law tests/test-maxwell-cooling tests/test-hard-spheres \
	tests/test-elastic-relaxation tests/test-loader tests/test-scene tests/test-determinism \
	tests/test-pipeline tests/test-kernels-nu tests/test-own-collide tests/test-abi
FORCING_TESTS = tests/test-forcing-params tests/test-forcing-balance \
	tests/test-forcing-maxwell-moments tests/test-forcing-nf-gaussian \
	tests/test-forcing-cauchy-1d tests/test-forcing-stability tests/test-forcing-source-tail \
	tests/test-forcing-splitting tests/test-forcing-exact-flows
# tests/test-ensemble.sh runs the campaign checker tests/ensemble-coverage
check_PROGRAMS = $(DSMC_TESTS) tests/ensemble-coverage
TESTS = $(DSMC_TESTS) tests/test-host.sh tests/test-driver.sh tests/test-headers.sh \
	tests/test-ensemble.sh tests/test-python.sh
dist_check_SCRIPTS = tests/test-host.sh tests/test-driver.sh tests/test-headers.sh \
	tests/test-ensemble.sh tests/test-python.sh
noinst_HEADERS = tests/tap.h tests/testutil.h tests/test-forcing-util.h

# Test plugins: broken on purpose (loader tests) or instrumented.
TEST_PLUGIN_LDFLAGS = -module -avoid-version -no-undefined -rpath /nowhere $(AM_LDFLAGS)
check_LTLIBRARIES = tests/plugins/badabi.la tests/plugins/shortdesc.la \
	tests/plugins/nosymbol.la tests/plugins/nocollide.la tests/plugins/counting.la \
	tests/plugins/misnamed.la tests/plugins/olddesc.la tests/plugins/longdesc.la \
	tests/plugins/newdesc.la tests/plugins/damped.la
tests_plugins_badabi_la_SOURCES = tests/plugins/badabi.c
tests_plugins_badabi_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_shortdesc_la_SOURCES = tests/plugins/shortdesc.c
tests_plugins_shortdesc_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_nosymbol_la_SOURCES = tests/plugins/nosymbol.c
tests_plugins_nosymbol_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_nocollide_la_SOURCES = tests/plugins/nocollide.c
tests_plugins_nocollide_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_misnamed_la_SOURCES = tests/plugins/misnamed.c
tests_plugins_misnamed_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_olddesc_la_SOURCES = tests/plugins/olddesc.c
tests_plugins_olddesc_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_longdesc_la_SOURCES = tests/plugins/longdesc.c
tests_plugins_longdesc_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_newdesc_la_SOURCES = tests/plugins/newdesc.c
tests_plugins_newdesc_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_damped_la_SOURCES = tests/plugins/damped.c
tests_plugins_damped_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_damped_la_LIBADD = $(PLUGIN_LIBS)
tests_plugins_counting_la_SOURCES = tests/plugins/counting.c
tests_plugins_counting_la_LDFLAGS = $(TEST_PLUGIN_LDFLAGS)
tests_plugins_counting_la_LIBADD = $(PLUGIN_LIBS)

# ---- benchmarks (make bench; not part of check) ----
EXTRA_PROGRAMS = tests/bench/bench-kernels
tests_bench_bench_kernels_SOURCES = tests/bench/bench-kernels.c
bench: tests/bench/bench-kernels$(EXEEXT) $(BUILTIN_PLUGINS)
	DSMC_PLUGIN_PATH='$(abs_top_builddir)/plugins' ./tests/bench/bench-kernels$(EXEEXT)
CLEANFILES = $(EXTRA_PROGRAMS) python/dsmc/_config.py
.PHONY: bench

# ---- every number and plot of doc/results.md (make figures; ~10 CPU minutes) ----
# Into $(FIGURES_DIR) (default: figures/ in the build folder); the tracked
# doc/results and doc/figures are rewritten only with FIGURES_DIR=$(abs_top_srcdir)/doc.
FIGURES_DIR = $(abs_top_builddir)/figures
figures: all
	sh $(srcdir)/examples/figures/regenerate.sh $(abs_top_builddir) $(FIGURES_DIR) $(FIGURES_STAGES)
.PHONY: figures

# ---- Python bindings: the dsmc package (python/dsmc) over the public C API ----
# _config.py records where libdsmc is installed, so the installed package
# loads that library; the build tree's tests use $DSMC_LIBRARY instead.
if HAVE_PYTHON
dsmcpythondir = $(pythondir)/dsmc
dsmcpython_PYTHON = python/dsmc/__init__.py python/dsmc/_capi.py python/dsmc/_handle.py \
	python/dsmc/errors.py python/dsmc/plugins.py python/dsmc/scene.py python/dsmc/sim.py \
	python/dsmc/theory.py
nodist_dsmcpython_PYTHON = python/dsmc/_config.py
noinst_DATA = python/dsmc/_config.py
endif
python/dsmc/_config.py: Makefile
	$(AM_V_GEN)$(MKDIR_P) python/dsmc && \
	{ echo '"""Written by make: where the installed libdsmc is."""'; \
	  echo 'LIBDIR = "$(libdir)"'; echo 'PLUGINDIR = "$(pkglibdir)"'; \
	  echo 'VERSION = "$(VERSION)"'; } >$@-t && mv $@-t $@
# the C side of the Python tests: struct layouts and theory values
check_PROGRAMS += tests/python/oracle
tests_python_oracle_SOURCES = tests/python/oracle.c
EXTRA_DIST += examples/python/alpha_sweep.py examples/python/demo_fc.py \
	tests/python/common.py tests/python/tap.py tests/python/test_arrays.py \
	tests/python/test_c_agreement.py tests/python/test_errors.py \
	tests/python/test_examples.py tests/python/test_leak.py tests/python/test_newer_api.py \
	tests/python/test_plugins.py tests/python/test_theory.py
