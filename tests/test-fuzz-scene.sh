#!/bin/sh
# A short libFuzzer run of the scene parser (tests/fuzz-scene.c), seeded
# with examples/scenes: a fixed number of inputs from a fixed seed, so the
# run is repeatable and bounded (about 10 CPU seconds).  Any crash, leak,
# timeout or UBSan report fails the test and leaves the input in the log.
# Skipped when configure found no clang with libFuzzer.
# The long run: make -C build fuzz FUZZ_SECONDS=3600
fuzz=./tests/fuzz-scene
srcdir=${srcdir:-.}
runs=${DSMC_FUZZ_RUNS:-40000}
if [ ! -x "$fuzz" ]; then
  echo "1..0 # SKIP no libFuzzer (configure looks for clang with -fsanitize=fuzzer)"
  exit 0
fi
# The fuzzer carries clang's ASan runtime; plugins built with gcc's
# sanitizers (./quickstart asan) cannot load into it.  The normal build runs it.
case "${DSMC_SANITIZE_CFLAGS:-}" in
  *sanitize*) echo "1..0 # SKIP sanitizer build: the fuzzer runs in the normal build"; exit 0 ;;
esac
echo "1..1"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/dsmc-fuzz-XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
corpus=$tmp/corpus
mkdir "$corpus"
# -timeout is wall-clock per input (an input takes milliseconds: 60 s is a
# hang even on a loaded machine); -max_total_time (wall-clock) only cuts a
# slow run short, which then passes with the inputs it did (the stats say)
"$fuzz" -seed=1 -runs="$runs" -max_total_time=300 -timeout=60 -rss_limit_mb=2048 \
  -dict="$srcdir/tests/fuzz-scene.dict" -artifact_prefix="$tmp/" \
  "$corpus" "$srcdir/examples/scenes" >"$tmp/log" 2>&1
rc=$?
stats=$(grep -E '^(#[0-9]+|Done)' "$tmp/log" | tail -1)
if [ $rc -eq 0 ]; then
  echo "ok 1 - scene parser fuzzed: up to $runs inputs from seed 1, no crash/leak/UB ($stats)"
else
  echo "not ok 1 - scene parser fuzzed: exit $rc"
  tail -40 "$tmp/log" | sed 's/^/# /'
  for a in "$tmp"/crash-* "$tmp"/leak-* "$tmp"/timeout-*; do
    [ -f "$a" ] && { echo "# input $a:"; od -c "$a" | head -20 | sed 's/^/# /'; }
  done
fi
