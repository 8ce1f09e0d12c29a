# Builds the drag forcing plugin against an installed libdsmc.
#   make                    drag.so
#   make check              runs scene.ini with the installed dsmc driver
#   make install            copies drag.so into libdsmc's plugin directory
# If libdsmc is installed under a non-standard prefix, point pkg-config at it:
#   make PKG_CONFIG_PATH=$HOME/opt/lib/pkgconfig
PKG_CONFIG ?= pkg-config
export PKG_CONFIG_PATH

CFLAGS ?= -O2 -g
CFLAGS += -std=gnu11 -Wall -Wextra -fPIC
# dsmc-plugin.h (libdsmc's Cflags; they include GSL's, as libdsmc requires gsl)
PLUGIN_CFLAGS = $(shell $(PKG_CONFIG) --cflags libdsmc)
# a plugin needs GSL and libm, not -ldsmc: dsmc-plugin.h only declares the
# ABI structs (dsmc-sdk.h, if used, is static inline), and the host already
# has libdsmc loaded
PLUGIN_LIBS = $(shell $(PKG_CONFIG) --libs gsl) -lm
PLUGINDIR = $(shell $(PKG_CONFIG) --variable=plugindir libdsmc)
BINDIR = $(shell $(PKG_CONFIG) --variable=bindir libdsmc)
DSMC = $(BINDIR)/dsmc

all: drag.so

drag.so: drag.c
	@$(PKG_CONFIG) --exists libdsmc || { echo "pkg-config cannot find libdsmc.pc: set PKG_CONFIG_PATH to <prefix>/lib/pkgconfig" >&2; exit 1; }
	$(CC) $(CPPFLAGS) $(CFLAGS) $(PLUGIN_CFLAGS) -shared -o $@ drag.c $(LDFLAGS) $(PLUGIN_LIBS)

check: drag.so
	DSMC_PLUGIN_PATH=. $(DSMC) help drag
	DSMC_PLUGIN_PATH=. $(DSMC) run scene.ini -o drag-out

install: drag.so
	@test -n "$(PLUGINDIR)" || { echo "pkg-config cannot find libdsmc.pc" >&2; exit 1; }
	mkdir -p $(DESTDIR)$(PLUGINDIR)
	cp drag.so $(DESTDIR)$(PLUGINDIR)/drag.so

clean:
	rm -rf drag.so drag-out

.PHONY: all check install clean
