#!/bin/sh
# `dsmc run` as a release reviewer attacks it: wrong results reported as
# success, runs that never end, unsafe or mixed output folders, provenance,
# and a driver that explains itself.  Run by `make check` from the top build
# directory.
dsmc=./examples/dsmc/dsmc
scenes=${DSMC_SCENES:-examples/scenes}
tmp=${TMPDIR:-/tmp}/dsmc-run-$$
. "$(dirname "$0")/tap.sh"
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
base="$tmp/base.ini"
printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\nalpha = 0.8\n[run]\ncollisions = 2\n' >"$base"

# ---- 1. observe.every = 1e-300: an overflowing row count was a "success"
$dsmc run "$base" -o "$tmp/ev" observe.every=1e-300 >"$tmp/out" 2>&1
rc=$?
show "$tmp/out"
check "observe.every = 1e-300 fails (rc 1) and names observe.every" \
  "[ $rc -eq 1 ] && grep -q 'observe.every = 1e-300' '$tmp/out' && [ ! -e '$tmp/ev' ]"

# ---- 2 and 17. forced runs in collisions end on every observation exactly
$dsmc run "$scenes/wn-hard-2d.ini" -o "$tmp/dt5" system.particles=200 run.dt=5 \
  observe.every=0.5 run.collisions=3 observe.hist_from=0 >"$tmp/out" 2>&1
rc=$?
check "a splitting step (dt = 5) longer than observe.every = 0.5 runs (rc 0)" "[ $rc -eq 0 ]"
check "and each row is at k x 0.5 collisions per particle exactly" \
  "[ \"\$(tail -n +2 '$tmp/dt5/timeseries.tsv' | cut -f2 | tr '\n' ' ')\" = '0 0.5 1 1.5 2 2.5 3 ' ]"
$dsmc run "$scenes/wn-hard-2d.ini" -o "$tmp/d300" system.particles=200 wn.D=1e300 \
  run.collisions=3 >"$tmp/out" 2>&1
check "wn.D = 1e300 runs without a negative collision count (rc 0)" "[ $? -eq 0 ]"
show "$tmp/out"
printf '[system]\ndim = 2\nparticles = 400\n[kernel custom]\nalpha = 0.5\nnu = -2\nsigma = 1\ngcut = 0.05\n[forcing wn]\nD = 0.01\n[run]\ncollisions = 4\ndt_collisions = 0.1\n' >"$tmp/nu.ini"
$dsmc run "$tmp/nu.ini" -o "$tmp/nu" >"$tmp/out" 2>&1
check "forced nu = -2 with the default observations runs (rc 0)" "[ $? -eq 0 ]"
check "and ends at 4 collisions per particle, not past them" \
  "[ \"\$(tail -1 '$tmp/nu/timeseries.tsv' | cut -f2)\" = 4 ]"

# ---- 3. t beyond a double (N = 2) and T = 0 (alpha = 0) printed from logs
printf '[system]\ndim = 2\nparticles = 2\n[kernel hard]\nalpha = 0.5\n[run]\ncollisions = 1e6\n' >"$tmp/n2.ini"
$dsmc run "$tmp/n2.ini" -o "$tmp/n2" >"$tmp/out" 2>&1
check "N = 2 over 1e6 collisions: no inf in the TSV or on stdout" \
  "! grep -qi 'inf' '$tmp/n2/timeseries.tsv' '$tmp/out'"
check "and the last t has a decimal exponent beyond 1e4932" \
  "tail -1 '$tmp/n2/timeseries.tsv' | cut -f1 | grep -qE '^[1-9][.0-9]*e\\+[0-9]{5,}$'"
printf '[system]\ndim = 3\nparticles = 100\n[kernel hard]\nalpha = 0\n[run]\ncollisions = 1e4\n' >"$tmp/a0.ini"
$dsmc run "$tmp/a0.ini" -o "$tmp/a0" >"$tmp/out" 2>&1
show "$tmp/out"
check "alpha = 0 over 1e4 collisions: stdout has no t = inf or T = 0" \
  "! grep -qE 't = inf|T = 0,' '$tmp/out'"

# ---- 4. runs that would never end are refused with the estimate
refused() { # scene, overrides...
  s=$1
  shift
  # a refusal takes a fraction of a second; the timeout only keeps a run
  # that is wrongly accepted from hanging the suite (generous: sanitizers,
  # a loaded machine)
  timeout 300 $dsmc run "$s" -o "$tmp/never" "$@" >"$tmp/out" 2>&1
  rc=$?
  show "$tmp/out"
  [ $rc -eq 1 ] && grep -q 'refusing a run over the limits' "$tmp/out" &&
    grep -q 'estimated .* CPU' "$tmp/out" && grep -q 'run.force' "$tmp/out" && [ ! -e "$tmp/never" ]
}
# the uniform loop (cell_memory = 0 keeps the velocity cells out) needs weeks
printf '[system]\ndim = 2\nparticles = 1000\n[kernel custom]\nalpha = 0.5\nnu = -2\ngcut = 1e-6\n[run]\ncollisions = 5\ncell_memory = 0\n' >"$tmp/gcut.ini"
check "nu = -2, gcut = 1e-6 on the uniform loop (weeks) is refused with its estimate" \
  "refused '$tmp/gcut.ini' && grep -q 'over run.cell_memory' '$tmp/out'"
$dsmc check "$tmp/gcut.ini" run.cell_memory=4e9 >"$tmp/out" 2>&1
# minutes, not seconds: the pairs stuck under the cut-off cost gcut^nu / N
# candidates per collision (doc/design.md, "What a run costs")
check "with the velocity cells the same scene is estimated in CPU minutes" \
  "grep -qE '^estimated cost: .* CPU minutes .*velocity cells' '$tmp/out'"
check "collisions = 1e15 is refused" "refused '$base' run.collisions=1e15"
check "observe.every = 1e-12 (a TSV of 1e14 bytes) is refused" \
  "refused '$base' run.collisions=10 observe.every=1e-12"
printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\n[forcing wn]\n[run]\nduration = 1e300\ndt = 0.01\n' >"$tmp/wn300.ini"
check "duration = 1e300 with wn is refused" "refused '$tmp/wn300.ini'"
# free cooling at nu < 0 reaches T = 0 in a finite time t* (the rate grows
# as v0^nu): a duration past it never ends.  d + nu <= 0 must not slip
# through (a Maxwellian loss with no cut-off, kappa <= 0: "does not cool"),
# and d = 1, nu = -2 over 100 time units must not run for ever (t* = 2.7)
for dn in "1 -2" "2 -2" "2 -1"; do
  set -- $dn
  printf '[system]\ndim = %s\nparticles = 1000\n[kernel custom]\nalpha = 0.5\nnu = %s\nsigma = 1\ngcut = 0.01\n[run]\nduration = 100\n' "$1" "$2" >"$tmp/collapse.ini"
  timeout 300 $dsmc run "$tmp/collapse.ini" -o "$tmp/never" >"$tmp/out" 2>&1
  rc=$?
  show "$tmp/out"
  check "d = $1, nu = $2 free cooling over 100 time units (past T = 0) is refused, naming run.duration and t*" \
    "[ $rc -eq 1 ] && grep -q 'refusing run.duration = 100: free cooling with nu = $2 < 0 reaches T = 0' '$tmp/out' && grep -qE 'after t = [0-9.]+' '$tmp/out' && [ ! -e '$tmp/never' ]"
done
# the same d = 1 gas runs up to a tenth of its t* (about 2.7)
timeout 300 $dsmc run "$tmp/collapse.ini" -o "$tmp/short" kernel.nu=-2 system.dim=1 run.duration=0.27 >"$tmp/out" 2>&1
check "and a duration of a tenth of t* runs (rc 0)" "[ $? -eq 0 ] && [ -s '$tmp/short/timeseries.tsv' ]"
# a forcing's own work: source makes rate N dt events per sub-step
printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\nalpha = 0.8\n[forcing source]\nrate = 1e12\n[run]\ncollisions = 2\ndt = 0.01\n' >"$tmp/src.ini"
check "source rate = 1e12 is refused, its ~1e14 events in the estimate" \
  "refused '$tmp/src.ini' && grep -qE 'sub-steps making [0-9.]+e\+14 particle updates' '$tmp/out'"
check "and rate = 10 (a few thousand events) is not" \
  "! refused '$tmp/src.ini' source.rate=10 && [ -s '$tmp/never/timeseries.tsv' ]"
$dsmc check "$tmp/gcut.ini" >"$tmp/out" 2>&1
check "dsmc check prints the cost estimate" "grep -q '^estimated cost: .* CPU days' '$tmp/out'"
$dsmc check "$tmp/src.ini" >"$tmp/out" 2>&1
check "dsmc check prints the source scene's estimate with its events" \
  "grep -qE '^estimated cost: .* CPU days .*e\+14 particle updates' '$tmp/out'"
printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\n' >"$tmp/nolen.ini"
$dsmc check "$tmp/nolen.ini" >"$tmp/out" 2>&1
rc=$?
show "$tmp/out"
check "dsmc check: a scene without a run length is not 'valid' (rc 1, says so)" \
  "[ $rc -eq 1 ] && grep -q 'has no run length: set \[run\] collisions' '$tmp/out' && ! grep -q valid '$tmp/out'"

printf '[system]\ndim = 2\nparticles = 10\n[kernel soft]\n[run]\ncollisions = 1\n' >"$tmp/soft.ini"
$dsmc check "$tmp/soft.ini" >"$tmp/out" 2>&1
check "dsmc check reports a plugin init error too (rc 1), not 'valid'" \
  "[ $? -eq 1 ] && grep -q 'give exactly one of a' '$tmp/out' && ! grep -q valid '$tmp/out'"

# ---- 4 and 8. --force runs it; SIGINT / SIGTERM end it cleanly
interrupted() { # signal, outdir, scene, extra args
  sig=$1
  out=$2
  scene=$3
  shift 3
  $dsmc run "$scene" -o "$out" "$@" >"$tmp/out" 2>&1 &
  pid=$!
  # signal only once the run has opened its temporaries in OUT: the handler
  # is installed before that, so a slow start (sanitizers, a loaded machine)
  # cannot make the signal arrive first (the bound, about 10 minutes, only
  # ends the wait for a run that never gets there); the checks need no row
  # beyond the header, so the pause that lets it write some is no condition
  i=0
  while [ $i -lt 6000 ] && [ -z "$(hidden "$out")" ] && kill -0 $pid 2>/dev/null; do
    sleep 0.1
    i=$((i + 1))
  done
  sleep 1
  case $sig in # a pair: two in a row, or the second 1 ms after the first
    *+*) kill -s "${sig%+*}" $pid; kill -s "${sig#*+}" $pid ;;
    */*) kill -s "${sig%/*}" $pid; sleep 0.001; kill -s "${sig#*/}" $pid ;;
    *) kill -s "$sig" $pid ;;
  esac
  signalled=$(date +%s)
  # a run that ignores the signal must not hang the suite; one that obeys
  # stops within 2^16 collision candidates or ~2^20 source events (milliseconds)
  (sleep 300 && kill -s KILL $pid) >/dev/null 2>&1 &
  watchdog=$!
  wait $pid
  rc=$?
  waited=$(($(date +%s) - signalled))
  kill $watchdog 2>/dev/null
  show "$tmp/out"
  echo "# rc $rc"
}
interrupted INT "$tmp/int" "$base" run.collisions=1e15 --force
check "--force runs the refused scene; SIGINT stops it with rc 130" "[ $rc -eq 130 ]"
check "and the message says interrupted and where the output is" \
  "grep -q 'interrupted after .* collisions per particle.*output in' '$tmp/out'"
check "the complete rows are kept, run.tsv says interrupted" \
  "head -1 '$tmp/int/timeseries.tsv' | grep -q '^t	collisions' && grep -q '^status	interrupted' '$tmp/int/run.tsv'"
check "no temporary file is left after SIGINT" "[ -z \"\$(hidden '$tmp/int')\" ]"
interrupted TERM "$tmp/term" "$base" run.collisions=1e15 run.force=yes
check "run.force = yes runs it too; SIGTERM stops it with rc 143, no temporary left" \
  "[ $rc -eq 143 ] && [ -s '$tmp/term/timeseries.tsv' ] && [ -z \"\$(hidden '$tmp/term')\" ]"
# GNU timeout -s INT signals the child and then its group: a repeat within
# a short window is the same request, the run still ends cleanly
for pair in INT+INT INT/INT TERM+INT; do
  interrupted "$pair" "$tmp/pair" "$base" run.collisions=1e15 --force
  check "a pair of signals ($pair): one clean stop, timeseries.tsv and run.tsv kept, no temporary" \
    "[ -s '$tmp/pair/timeseries.tsv' ] && grep -q '^status	interrupted' '$tmp/pair/run.tsv' && [ -z \"\$(hidden '$tmp/pair')\" ]"
  rm -rf "$tmp/pair"
done
# split, the first source sub-step alone has 5e14 events (weeks): the signal
# must reach inside it
interrupted INT "$tmp/srcint" "$tmp/src.ini" --force run.flows=split
check "SIGINT inside one long source sub-step stops it: rc 130, says where" \
  "[ $rc -eq 130 ] && grep -q \"inside a sub-step of forcing 'source'\" '$tmp/out' && grep -q '^status	interrupted' '$tmp/srcint/run.tsv'"
# exact (the default), events come between collision batches: a long run
# (at rate 1e12 the bulk would reach V at once, an error) stops between two
interrupted INT "$tmp/srcint2" "$tmp/src.ini" --force source.rate=1 run.collisions=1e15
check "SIGINT stops the exact source flow too: rc 130, interrupted between batches" \
  "[ $rc -eq 130 ] && grep -q 'interrupted after .* collisions per particle' '$tmp/out' && grep -q '^status	interrupted' '$tmp/srcint2/run.tsv'"

# a run that cannot end (d = 1, nu = -2 free cooling past its collapse, the
# collapse.ini above, forced) and one long collision batch (nu = -2 on the
# uniform loop at gcut = 0.001: one batch of N/2 collisions is ~1e9
# candidates, ~10 s): SIGINT reaches inside the batch.  Before the stop
# flag was read inside the loops both waited for their batch to end.
interrupted INT "$tmp/collint" "$tmp/collapse.ini" system.dim=1 kernel.nu=-2 --force
check "d = 1, nu = -2 past its collapse with --force: SIGINT stops it within 5 s (rc 130, rows kept)" \
  "[ $rc -eq 130 ] && [ $waited -le 5 ] && grep -q '^status	interrupted' '$tmp/collint/run.tsv' && [ \$(wc -l <'$tmp/collint/timeseries.tsv') -ge 2 ]"
printf '[system]\ndim = 2\nparticles = 20000\n[kernel custom]\nalpha = 0.5\nnu = -2\nsigma = 1\ngcut = 0.001\n[run]\ncollisions = 10\ncell_memory = 0\n' >"$tmp/longbatch.ini"
interrupted INT "$tmp/batchint" "$tmp/longbatch.ini" --force
check "SIGINT inside one collision batch of ~1e9 candidates stops it within 5 s (rc 130, status interrupted)" \
  "[ $rc -eq 130 ] && [ $waited -le 5 ] && grep -q '^status	interrupted' '$tmp/batchint/run.tsv' && awk -F'\\t' '\$1 == \"collisions\" && \$2 < 1 { ok = 1 } END { exit !ok }' '$tmp/batchint/run.tsv'"

# ---- 17b. a run in collisions with split forcings is as accurate as the
# exact flow: its last step was a Lie step C(tau) F(tau), so with a row every
# step each row came just after an unanswered heating and white-noise hard
# spheres ran 12 % hot (T 0.889 against 0.791).  Means of the rows after 60
# collisions per particle, standard errors from blocks of 20 rows; the split
# and exact runs must agree within 4 sigma (the old bias is ~40 sigma).
printf '[system]\ndim = 3\nparticles = 2000\nseed = 21\n[kernel hard]\nalpha = 0.5\n[forcing wn]\nD = 0.1\n[run]\ncollisions = 300\ndt_collisions = 0.5\n[observe]\nevery = 1\n' >"$tmp/lie.ini"
block_mean() { # timeseries -> "mean se" of T over rows after collisions 60
  awk -F'\t' 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == "T") c = i; next }
    $2 > 60 { s += $c; k++; if (k == 20) { b[nb++] = s / k; s = 0; k = 0 } }
    END { for (i = 0; i < nb; i++) m += b[i]; m /= nb
          for (i = 0; i < nb; i++) v += (b[i] - m) ^ 2
          printf "%.6f %.6f\n", m, sqrt(v / (nb - 1) / nb) }' "$1"
}
for fl in split exact; do
  $dsmc run "$tmp/lie.ini" -o "$tmp/lie-$fl" run.flows=$fl >"$tmp/out" 2>&1
done
ms=$(block_mean "$tmp/lie-split/timeseries.tsv")
me=$(block_mean "$tmp/lie-exact/timeseries.tsv")
echo "# T split (collisions): $ms; exact: $me"
check "split forcings in a run by collisions: mean T equals the exact flow's within 4 sigma" \
  "echo '$ms $me' | awk '{ d = \$1 - \$3; s = sqrt(\$2 ^ 2 + \$4 ^ 2); exit !(s > 0 && d * d < 16 * s * s) }'"

# ---- 6. a long override is not cut
m=$(seq 1 251 | awk '{printf "%s%.3f", (NR > 1 ? " " : ""), 1 + $1 / 1000}')
$dsmc run "$base" -o "$tmp/long" "observe.moments=$m" >"$tmp/out" 2>&1
check "an override of ${#m} characters keeps all 251 moments" \
  "[ \$(head -1 '$tmp/long/timeseries.tsv' | awk -F'\t' '{print NF}') -eq 257 ]"
printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\n[run]\ncollisions = 1\n[observe]\nmoments = %s\n' "$m" >"$tmp/long.ini"
$dsmc run "$tmp/long.ini" -o "$tmp/longf" >"$tmp/out" 2>&1
rc=$?
show "$tmp/out"
check "a scene line over the reader's limit is a clear error, not a cut" \
  "[ $rc -eq 2 ] && grep -q 'long.ini:8: line longer than' '$tmp/out'"

# ---- 7. a symlink planted at the old temporary name is not followed
mkdir -p "$tmp/sym"
echo precious >"$tmp/victim"
# exec keeps the shell's PID, the name 81e439b derived its temporary from
sh -c 'ln -s "$1" "$2/.timeseries.tsv.tmp$$"; exec "$3" run "$4" -o "$2"' sh \
  "$tmp/victim" "$tmp/sym" "$dsmc" "$base" >"$tmp/out" 2>&1
check "a planted symlink at .timeseries.tsv.tmpPID does not overwrite its target" \
  "[ \"\$(cat '$tmp/victim')\" = precious ]"

# ---- 8. a write failure between outputs leaves the previous run whole
hist="observe.histogram=yes observe.hist_bins=1000"
$dsmc run "$base" -o "$tmp/full" $hist >/dev/null 2>&1
cksum "$tmp/full/timeseries.tsv" "$tmp/full/histogram.tsv" >"$tmp/before"
# files may grow to 64 KB: the time series fits, the 1000-bins-per-decade
# histogram (~400 KB) does not
(trap '' XFSZ; ulimit -f 128; exec $dsmc run "$base" -o "$tmp/full" $hist system.seed=2 \
  observe.every=0.05) >"$tmp/out" 2>&1
rc=$?
show "$tmp/out"
cksum "$tmp/full/timeseries.tsv" "$tmp/full/histogram.tsv" >"$tmp/after"
check "a run whose histogram cannot be written fails (rc 1)" "[ $rc -eq 1 ]"
check "and the folder still holds the previous run's files, both" "cmp -s '$tmp/before' '$tmp/after'"
check "and no temporary file" "[ -z \"\$(hidden '$tmp/full')\" ]"

# ---- 9. rerunning with fewer outputs leaves no stale file
$dsmc run "$base" -o "$tmp/full" >/dev/null 2>&1
check "rerun without histogram: the old histogram.tsv is gone" "[ ! -e '$tmp/full/histogram.tsv' ]"

# ---- 10. provenance: scene.ini and run.tsv; scene.ini reproduces the run
$dsmc run "$scenes/wn-hard-2d.ini" -o "$tmp/p1" system.particles=300 run.collisions=4 \
  observe.every=0.5 observe.hist_from=1 system.seed=5 >/dev/null 2>&1
check "run.tsv records status, library, plugins, command, host, times, CPU" \
  "for k in status library kernel forcing command host start end cpu_seconds; do grep -q \"^\$k	.\" '$tmp/p1/run.tsv' || exit 1; done"
check "run.tsv records the command line with its overrides" \
  "grep -q '^command	.*dsmc run .*wn-hard-2d.ini -o .* system.seed=5' '$tmp/p1/run.tsv'"
check "scene.ini holds the overrides and the defaults" \
  "grep -q '^particles = 300' '$tmp/p1/scene.ini' && grep -q '^seed = 5' '$tmp/p1/scene.ini' && grep -q '^pairs = 100000' '$tmp/p1/scene.ini'"
$dsmc run "$tmp/p1/scene.ini" -o "$tmp/p2" >/dev/null 2>&1
check "dsmc run OUTDIR/scene.ini reproduces timeseries.tsv byte for byte" \
  "cmp -s '$tmp/p1/timeseries.tsv' '$tmp/p2/timeseries.tsv'"
check "and histogram.tsv, and scene.ini itself" \
  "cmp -s '$tmp/p1/histogram.tsv' '$tmp/p2/histogram.tsv' && cmp -s '$tmp/p1/scene.ini' '$tmp/p2/scene.ini'"

# ---- 14. GNU conventions: --help, --version, one-line errors with a reason
$dsmc --help >"$tmp/out" 2>"$tmp/err"
check "--help: usage on stdout, rc 0, points to man dsmc" \
  "[ $? -eq 0 ] && grep -q '^Usage: dsmc run' '$tmp/out' && grep -q 'man dsmc' '$tmp/out' && [ ! -s '$tmp/err' ]"
$dsmc --version >"$tmp/out" 2>&1
check "--version prints the version, rc 0" "[ $? -eq 0 ] && grep -qE '^dsmc \\(libdsmc\\) [0-9]+\\.[0-9]+' '$tmp/out'"
one_line_error() { # expected text, args...
  want=$1
  shift
  $dsmc "$@" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  show "$tmp/err"
  [ $rc -eq 2 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
    grep -q "^dsmc: .*$want" "$tmp/err"
}
check "dsmc alone: one line 'dsmc: no command given', rc 2" "one_line_error 'no command given'"
check "dsmc run without a scene: one line with the reason, rc 2" "one_line_error 'no scene file given' run"
check "dsmc foo: one line 'unknown command', rc 2" "one_line_error \"unknown command 'foo'\" foo"
check "dsmc run SCENE --bogus: one line 'unknown option', rc 2" "one_line_error \"unknown option '--bogus'\" run '$base' --bogus"
printf '[sytem]\ndim = 2\n' >"$tmp/sytem.ini"
check "a misspelt section gets a suggestion" "one_line_error 'unknown section \\[sytem\\] (did you mean \\[system\\]?)' check '$tmp/sytem.ini'"
printf '[system]\ndim = 2\nparticles = 10\n[kernal hard]\n' >"$tmp/kernal.ini"
check "a misspelt plugin section kind too" "one_line_error 'did you mean \\[kernel hard\\]?' check '$tmp/kernal.ini'"

# ---- paths over the limit are an error, never cut: one line that names the
# folder and the limit, and nothing written (folders of 100-character names)
long_path() { # LENGTH: a path under $tmp/toolong of about LENGTH characters
  p="$tmp/toolong"
  while [ ${#p} -lt $(($1 - 100)) ]; do p="$p/$(printf '%099d' 0)"; done
  while [ ${#p} -lt "$1" ]; do p="${p}x"; done
  echo "$p"
}
for len in 5000 4060; do
  lp=$(long_path $len)
  $dsmc run "$base" -o "$lp" >"$tmp/out" 2>&1
  rc=$?
  show "$tmp/out"
  check "an output folder of ${#lp} characters fails (rc 1) with one line naming it and the limit" \
    "[ $rc -eq 1 ] && [ \$(wc -l <'$tmp/out') -eq 1 ] && grep -q \"output folder '$tmp/toolong/0.*' is ${#lp} characters long, over the limit of 4030\" '$tmp/out'"
  check "and writes nothing" "[ ! -e '$tmp/toolong' ]"
done
lp=$(long_path 5000)
$dsmc resume "$lp" >"$tmp/out" 2>&1
rc=$?
check "dsmc resume of a 5000-character folder: rc 1, one line with the limit" \
  "[ $rc -eq 1 ] && [ \$(wc -l <'$tmp/out') -eq 1 ] && grep -q 'over the limit of 4030' '$tmp/out'"
$dsmc ensemble "$base" -o "$lp" --replicas 2 >"$tmp/out" 2>&1
rc=$?
check "dsmc ensemble into a 5000-character folder: rc 2, the limit named, nothing written" \
  "[ $rc -eq 2 ] && grep -q 'campaign folder .* over the limit of 3968' '$tmp/out' && [ ! -e '$tmp/toolong' ]"

# ---- 15. the progress line (on a terminal) never shows a zero rate
script -qec "$dsmc run '$base' -o '$tmp/prog' run.collisions=10000 system.particles=2000" /dev/null \
  >"$tmp/prog.out" 2>&1
tr '\r' '\n' <"$tmp/prog.out" | grep '%' >"$tmp/prog.lines"
show "$tmp/prog.lines" | tail -5
check "the progress line shows percent" "grep -q '100.0%' '$tmp/prog.lines'"
check "and never '0 collisions/s' or '0 s left' before the end" \
  "! grep -qE '(^| )0 collisions/s| 0 s left' '$tmp/prog.lines'"
echo "1..$n"
