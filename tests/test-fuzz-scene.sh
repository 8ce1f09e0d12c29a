#!/bin/sh
# Short libFuzzer runs, each a fixed number of inputs from a fixed seed, so
# they are repeatable and bounded (about 20 CPU seconds in all):
#   1. the scene parser (tests/fuzz-scene.c), seeded with examples/scenes;
#   2. campaign.ini against the one a rerun writes (tests/fuzz-campaign.c),
#      seeded with campaign files written here;
#   3. run checkpoints (tests/fuzz-checkpoint.c), seeded with checkpoints of
#      stopped runs that the target writes itself (DSMC_FUZZ_MAKE_SEEDS).
# Any crash, leak, timeout or UBSan report fails its check and leaves the
# input in the log.  Skipped when configure found no clang with libFuzzer.
# The long run of the parser: make -C build fuzz FUZZ_SECONDS=3600
srcdir=${srcdir:-.}
runs=${DSMC_FUZZ_RUNS:-40000}
if [ ! -x ./tests/fuzz-scene ]; then
  echo "1..0 # SKIP no libFuzzer (configure looks for clang with -fsanitize=fuzzer)"
  exit 0
fi
# The fuzzer carries clang's ASan runtime; plugins built with gcc's
# sanitizers (./quickstart asan) cannot load into it.  The normal build runs it.
case "${DSMC_SANITIZE_CFLAGS:-}" in
  *sanitize*) echo "1..0 # SKIP sanitizer build: the fuzzer runs in the normal build"; exit 0 ;;
esac
echo "1..3"
tmp=$(mktemp -d "${TMPDIR:-/tmp}/dsmc-fuzz-XXXXXX") || exit 1
trap 'rm -rf "$tmp"' EXIT
n=0

# fuzz NAME WHAT RUNS SEEDS [libFuzzer options]: one check
fuzz() {
  name=$1 what=$2 nruns=$3 seeds=$4
  shift 4
  n=$((n + 1))
  corpus=$tmp/corpus-$name
  mkdir "$corpus"
  # -timeout is wall-clock per input (an input takes milliseconds: 60 s is a
  # hang even on a loaded machine); -max_total_time (wall-clock) only cuts a
  # slow run short, which then passes with the inputs it did (the stats say)
  "./tests/fuzz-$name" -seed=1 -runs="$nruns" -max_total_time=300 -timeout=60 \
    -rss_limit_mb=2048 -artifact_prefix="$tmp/$name-" "$@" "$corpus" "$seeds" \
    >"$tmp/$name.log" 2>&1
  rc=$?
  stats=$(grep -E '^(#[0-9]+|Done)' "$tmp/$name.log" | tail -1)
  if [ $rc -eq 0 ]; then
    echo "ok $n - $what fuzzed: up to $nruns inputs from seed 1, no crash/leak/UB ($stats)"
  else
    echo "not ok $n - $what fuzzed: exit $rc"
    tail -40 "$tmp/$name.log" | sed 's/^/# /'
    for a in "$tmp/$name"-crash-* "$tmp/$name"-leak-* "$tmp/$name"-timeout-*; do
      [ -f "$a" ] && { echo "# input $a:"; od -c "$a" | head -20 | sed 's/^/# /'; }
    done
  fi
}

fuzz scene "scene parser" "$runs" "$srcdir/examples/scenes" -dict="$srcdir/tests/fuzz-scene.dict"

mkdir "$tmp/campaign-seeds"
c=$tmp/campaign-seeds
printf '# dsmc ensemble campaign; rerunning the same command resumes it\n[campaign]\nlibdsmc = 0.1.0\nscene = scenes/wn.ini\nscene_fnv1a = 0123456789abcdef\nreplicas = 2\nstream_base = 0\naverage_from = later half\noverride = run.collisions=5\nsweep = kernel.alpha=0.5,0.9\n' >"$c/same"
sed 's|^scene = .*|scene = /elsewhere/wn.ini|' "$c/same" >"$c/moved"
sed 's|^replicas = 2|replicas = 3|' "$c/same" >"$c/other"
head -c 70 "$c/same" >"$c/truncated"
fuzz campaign "campaign.ini" "$runs" "$c" -dict="$srcdir/tests/fuzz-campaign.dict"

mkdir "$tmp/checkpoint-seeds"
DSMC_FUZZ_MAKE_SEEDS=$tmp/checkpoint-seeds ./tests/fuzz-checkpoint >"$tmp/seeds.log" 2>&1 ||
  { cat "$tmp/seeds.log" | sed 's/^/# /'; }
fuzz checkpoint "run checkpoint" "$((runs / 10))" "$tmp/checkpoint-seeds"
