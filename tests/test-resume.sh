#!/bin/sh
# Checkpoints and `dsmc resume`: a run killed with SIGKILL after a
# checkpoint and resumed (even twice) gives timeseries.tsv and histogram.tsv
# byte-identical to the same run unbroken, free cooling and forced (white
# noise by its exact flow and by splitting, the Gaussian thermostat), the
# velocity cells and the speed classes (also equal to the run without
# checkpoints: their tables and order are in the checkpoint), and
# weighted runs ([weights]: d = 1 Maxwell, hard spheres under white noise);
# SIGINT still ends a checkpointed run cleanly and the run can be resumed; a
# folder without checkpoint, a finished run, a truncated or corrupt
# checkpoint, missing rows, an edited scene.ini and a damaged weighted
# checkpoint are refused with one line naming the file and the problem,
# rc 1, and the folder left as it was.  The kills wait
# for the file they are about (no fixed sleeps), so a slow start cannot
# make them miss.  Run by `make check` from the top build directory.
dsmc=./examples/dsmc/dsmc
scenes=${DSMC_SCENES:-examples/scenes}
tmp=${TMPDIR:-/tmp}/dsmc-resume-$$
. "$(dirname "$0")/tap.sh"
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT

# waits (at most 120 s) until the test `$1` holds or process $2 has ended
wait_for() {
  i=0
  while [ $i -lt 6000 ] && ! eval "$1" && kill -0 "$2" 2>/dev/null; do
    sleep 0.02
    i=$((i + 1))
  done
}
# ends process $1 with signal $2 and waits for it; rc in $rc
stop() {
  kill -s "$2" "$1" 2>/dev/null
  (sleep 120 && kill -s KILL "$1") >/dev/null 2>&1 &
  watchdog=$!
  wait "$1" 2>/dev/null # no "Killed" notice on stderr
  rc=$?
  kill $watchdog 2>/dev/null
}

# the same run unbroken, into DIR.ref: scene, DIR, overrides
reference() {
  s=$1
  d=$2
  shift 2
  $dsmc run "$s" -o "$d.ref" "$@" >"$tmp/out" 2>&1 || show "$tmp/out"
}
# starts the run in the background; pid in $pid
start() {
  s=$1
  d=$2
  shift 2
  $dsmc run "$s" -o "$d" "$@" >"$tmp/run.out" 2>&1 &
  pid=$!
}
# killed: SIGKILL once the first checkpoint is there; the folder then has
# the checkpoint and no finished file
killed() {
  wait_for "[ -e '$1/checkpoint.dsmc' ]" $pid
  stop $pid KILL
  [ $rc -eq 137 ] && [ -e "$1/checkpoint.dsmc" ] && [ ! -e "$1/timeseries.tsv" ]
}
resume() { # DIR: dsmc resume DIR, its output shown, rc in $rc
  $dsmc resume "$1" >"$tmp/out" 2>&1
  rc=$?
  show "$tmp/out"
}
same() { # DIR: the resumed run's files against DIR.ref's
  for f in timeseries.tsv histogram.tsv; do
    if [ -e "$1.ref/$f" ]; then cmp "$1.ref/$f" "$1/$f" || return 1; fi
  done
  [ -s "$1/timeseries.tsv" ]
}
finished() { # DIR: complete, no checkpoint, no temporary
  grep -q '^status	complete' "$1/run.tsv" && [ ! -e "$1/checkpoint.dsmc" ] && [ -z "$(hidden "$1")" ]
}

# ---- 1. free cooling with a histogram and every observable: SIGKILL, resume
fc="$tmp/fc.ini"
printf '[system]\ndim = 2\nparticles = 2000\nseed = 3\n[kernel hard]\nalpha = 0.8\n[run]\ncollisions = 20\ncheckpoint_every = 4\n[observe]\nevery = 0.1\na2 = yes\nmoments = 3\npair_moments = 1 2\npairs = 50000\nhistogram = yes\nhist_from = 2\n' >"$fc"
reference "$fc" "$tmp/fc"
start "$fc" "$tmp/fc"
check "free cooling: killed (SIGKILL) after a checkpoint, before its end" "killed '$tmp/fc'"
check "scene.ini of the run records checkpoint_every" "grep -q '^checkpoint_every = 4' '$tmp/fc.ref/scene.ini'"
resume "$tmp/fc"
check "dsmc resume continues it (rc 0)" "[ $rc -eq 0 ]"
check "timeseries.tsv and histogram.tsv are byte-identical to the unbroken run's" "same '$tmp/fc'"
check "and scene.ini too" "cmp -s '$tmp/fc.ref/scene.ini' '$tmp/fc/scene.ini'"
check "the finished run removed its checkpoint and left no temporary" "finished '$tmp/fc'"
check "run.tsv records the resume and the estimate of what was left" \
  "grep -q '^resumed	1 time; last from observation [1-9][0-9]* (estimated .* CPU seconds left) by .*dsmc resume' '$tmp/fc/run.tsv'"
check "and the first part's command" "grep -q '^command	.*dsmc run .*fc.ini' '$tmp/fc/run.tsv'"
left=$(sed -n 's/^resumed.*(estimated \([^ ]*\) CPU seconds left).*/\1/p' "$tmp/fc/run.tsv")
whole=$(sed -n 's/^estimated_cpu_seconds	//p' "$tmp/fc/run.tsv")
check "the estimate left ($left s) is below the whole run's ($whole s)" \
  "awk -v a='$left' -v b='$whole' 'BEGIN { exit !(a + 0 > 0 && a + 0 < b + 0) }'"
resume "$tmp/fc"
check "resuming the finished run: rc 1, one line saying it is complete" \
  "[ $rc -eq 1 ] && [ \$(wc -l <'$tmp/out') -eq 1 ] && grep -q '^dsmc: .*fc: the run there is complete' '$tmp/out'"

# ---- 2. forced runs: white noise by its exact (lazy) flow, by splitting,
# and the Gaussian thermostat; killed twice, resumed twice
forced() { # name, scene, overrides
  name=$1
  s=$2
  shift 2
  d="$tmp/$name"
  reference "$s" "$d" "$@"
  start "$s" "$d" "$@"
  killed "$d" || return 1
  tmpname=$(hidden "$d" | grep '^\.timeseries\.tsv\.')
  $dsmc resume "$d" >"$tmp/out" 2>&1 &
  pid=$!
  # the resumed part's first checkpoint drops the rows it came from
  wait_for "[ ! -e '$d/$tmpname' ]" $pid
  stop $pid KILL
  [ $rc -eq 137 ] || { echo "# second part ended with rc $rc"; return 1; }
  $dsmc resume "$d" >"$tmp/out" 2>&1 || { show "$tmp/out"; return 1; }
  same "$d" && finished "$d" && grep -q '^resumed	2 times' "$d/run.tsv"
}
wn="system.particles=2000 run.collisions=12 observe.every=0.1 run.checkpoint_every=3 observe.hist_from=0"
check "white noise (exact flow), killed twice: the same files as unbroken" \
  "forced wn '$scenes/wn-hard-2d.ini' $wn"
check "white noise by splitting (run.flows = split): the same" \
  "forced wns '$scenes/wn-hard-2d.ini' $wn run.flows=split"
# long enough (20000 particles, 30 collisions each) that the resumed part
# outlives the 20 ms poll after its first checkpoint: at 1500 x 12 it could
# finish before the kill landed
printf '[system]\ndim = 3\nparticles = 20000\nseed = 4\n[kernel maxwell]\nalpha = 0.6\n[forcing gaussian]\n[run]\ncollisions = 30\ndt_collisions = 0.2\ncheckpoint_every = 3\n[observe]\nevery = 0.1\nmoments = 4\n' >"$tmp/g.ini"
check "the Gaussian thermostat, Maxwell molecules 3D: the same" "forced g '$tmp/g.ini'"

# ---- 2a. the pair-selection tables (velocity cells for nu < 0, speed
# classes for nu > 1) carry over from row to row and into the checkpoint
# with their order: the run with checkpoints, the same run without, and
# the run killed twice and resumed give the same files
tables() { # name, scene
  forced "$1" "$2" || return 1
  $dsmc run "$2" -o "$tmp/$1.none" run.checkpoint_every=0 >"$tmp/out" 2>&1 || { show "$tmp/out"; return 1; }
  for f in timeseries.tsv histogram.tsv; do cmp "$tmp/$1.ref/$f" "$tmp/$1.none/$f" || return 1; done
}
printf '[system]\ndim = 2\nparticles = 20000\nseed = 6\n[kernel custom]\nalpha = 0.5\nnu = -2\ngcut = 0.001\n[run]\ncollisions = 10\ncheckpoint_every = 10\n[observe]\nevery = 0.1\nhistogram = yes\n' >"$tmp/cells.ini"
check "velocity cells (nu = -2, gcut = 0.001): without checkpoints = with = killed twice and resumed" \
  "tables cells '$tmp/cells.ini'"
printf '[system]\ndim = 3\nparticles = 100000\nseed = 7\n[kernel custom]\nalpha = 0.7\nnu = 2\n[run]\ncollisions = 6\ncheckpoint_every = 10\n[observe]\nevery = 0.05\nhistogram = yes\n' >"$tmp/classes.ini"
check "speed classes (nu = 2): without checkpoints = with = killed twice and resumed" \
  "tables classes '$tmp/classes.ini'"

# ---- 2b. weighted runs ([weights]): the particles, weights, counters and
# the histogram's batch-means errors carried; killed twice, resumed twice
weighted_same() { # DIR: run.tsv's line of what the weighted mode did, as unbroken
  [ "$(grep '^pair_selection' "$1/run.tsv")" = "$(grep '^pair_selection' "$1.ref/run.tsv")" ] &&
    grep -q '^pair_selection	weighted particles: .* [1-9][0-9]* reductions' "$1/run.tsv"
}
tw="system.particles=2000 weights.particles=8000 weights.per_ln_c=300 run.duration=400 observe.hist_from=20 run.checkpoint_every=40"
check "weighted Maxwell d = 1, Gaussian thermostat (tail-maxwell-1d), killed twice: the same files as unbroken" \
  "forced tw '$scenes/tail-maxwell-1d.ini' $tw && weighted_same '$tmp/tw'"
printf '[system]\ndim = 3\nparticles = 1500\nseed = 5\n[kernel hard]\nalpha = 0.5\n[forcing wn]\nD = 0.1\n[run]\ncollisions = 40\ndt_collisions = 0.2\ncheckpoint_every = 8\n[observe]\nevery = 0.1\na2 = yes\npair_moments = 1\npairs = 20000\nhistogram = yes\nhist_from = 1\n[weights]\nparticles = 4000\n' >"$tmp/wh.ini"
check "weighted hard spheres d = 3 under white noise, with a2, pair moments, histogram: the same" \
  "forced wh '$tmp/wh.ini' && weighted_same '$tmp/wh'"

# ---- 3. SIGINT during a checkpointed run: a clean end, then resume
d="$tmp/int"
reference "$fc" "$d"
start "$fc" "$d"
wait_for "[ -e '$d/checkpoint.dsmc' ]" $pid
stop $pid INT
show "$tmp/run.out"
check "SIGINT ends a checkpointed run with rc 130" "[ $rc -eq 130 ]"
check "run.tsv: interrupted, and it can be resumed from its checkpoint" \
  "grep -q '^status	interrupted after .*resumed from its checkpoint at observation' '$d/run.tsv'"
check "the checkpoint is kept, no temporary is left" "[ -e '$d/checkpoint.dsmc' ] && [ -z \"\$(hidden '$d')\" ]"
cp "$d/scene.ini" "$tmp/scene.keep"
sed -i 's/^alpha = 0.8/alpha = 0.5/' "$d/scene.ini"
ls -l --time-style=full-iso "$d" >"$tmp/before"
cksum "$d"/* >>"$tmp/before"
resume "$d"
ls -l --time-style=full-iso "$d" >"$tmp/after"
cksum "$d"/* >>"$tmp/after"
check "an edited scene.ini is refused: rc 1, one line naming scene.ini" \
  "[ $rc -eq 1 ] && [ \$(wc -l <'$tmp/out') -eq 1 ] && grep -q '^dsmc: .*int/scene.ini: changed since the checkpoint' '$tmp/out'"
check "and the folder is as it was" "cmp -s '$tmp/before' '$tmp/after'"
cp "$tmp/scene.keep" "$d/scene.ini"
resume "$d"
check "with scene.ini restored the interrupted run resumes (rc 0)" "[ $rc -eq 0 ]"
check "to the unbroken run's files, and finishes clean" "same '$d' && finished '$d'"

# ---- 4. bad folders and checkpoints: one line, rc 1, nothing changed
refused() { # what, expected message, dir
  want=$2
  dir=$3
  ls -l --time-style=full-iso -A "$dir" >"$tmp/before" 2>&1
  cksum "$dir"/* "$dir"/.[!.]* >>"$tmp/before" 2>/dev/null
  $dsmc resume "$dir" >"$tmp/out" 2>"$tmp/err"
  rc=$?
  show "$tmp/err"
  ls -l --time-style=full-iso -A "$dir" >"$tmp/after" 2>&1
  cksum "$dir"/* "$dir"/.[!.]* >>"$tmp/after" 2>/dev/null
  [ $rc -eq 1 ] && [ ! -s "$tmp/out" ] && [ "$(wc -l <"$tmp/err")" -eq 1 ] &&
    grep -q "^dsmc: .*$want" "$tmp/err" && cmp -s "$tmp/before" "$tmp/after"
}
# a killed run to damage copies of
d="$tmp/k"
start "$fc" "$d"
killed "$d"
mkdir -p "$tmp/plain"
$dsmc run "$fc" -o "$tmp/plain" run.checkpoint_every=0 run.collisions=1 >/dev/null 2>&1
rm -f "$tmp/plain/run.tsv"
check "a folder without checkpoint" "refused x 'plain/checkpoint.dsmc: no checkpoint to resume' '$tmp/plain'"
check "a folder that does not exist" "refused x 'nowhere: no such folder' '$tmp/nowhere'"
# a FIFO where a file is read: refused at once, never waited on (the
# timeout only keeps a blocked resume from hanging the suite)
mkdir -p "$tmp/fifo"
mkfifo "$tmp/fifo/checkpoint.dsmc"
timeout 60 $dsmc resume "$tmp/fifo" >"$tmp/out" 2>&1
rc=$?
show "$tmp/out"
check "a FIFO at checkpoint.dsmc: refused at once (rc 1, not a regular file)" \
  "[ $rc -eq 1 ] && grep -q 'fifo/checkpoint.dsmc: not a regular file' '$tmp/out'"
rm -f "$tmp/fifo/checkpoint.dsmc"
mkfifo "$tmp/fifo/run.tsv"
timeout 60 $dsmc resume "$tmp/fifo" >"$tmp/out" 2>&1
rc=$?
check "a FIFO at run.tsv of a folder without checkpoint: refused at once (rc 1)" \
  "[ $rc -eq 1 ] && grep -q 'no checkpoint to resume' '$tmp/out'"
damaged() { # name: a copy of the killed run's folder
  rm -rf "$tmp/$1"
  cp -a "$d" "$tmp/$1"
  echo "$tmp/$1"
}
c=$(damaged trunc)
size=$(wc -c <"$c/checkpoint.dsmc")
head -c $((size / 2)) "$d/checkpoint.dsmc" >"$c/checkpoint.dsmc"
check "a checkpoint cut to half its size" "refused x 'trunc/checkpoint.dsmc: corrupt or truncated' '$c'"
head -c 10 "$d/checkpoint.dsmc" >"$c/checkpoint.dsmc"
check "a checkpoint cut inside its header" "refused x 'trunc/checkpoint.dsmc: truncated' '$c'"
: >"$c/checkpoint.dsmc"
check "an empty checkpoint" "refused x 'trunc/checkpoint.dsmc: truncated' '$c'"
c=$(damaged flip)
printf 'X' | dd of="$c/checkpoint.dsmc" bs=1 seek=$((size - 100)) conv=notrunc 2>/dev/null
check "a checkpoint with a changed byte" "refused x 'flip/checkpoint.dsmc: corrupt or truncated: CRC-32' '$c'"
c=$(damaged foreign)
cp "$fc" "$c/checkpoint.dsmc"
check "a scene where the checkpoint should be" "refused x 'not a libdsmc run checkpoint' '$c'"
c=$(damaged norows)
rm -f "$c"/.timeseries.tsv.*
check "a checkpoint whose rows are gone" "refused x 'norows/checkpoint.dsmc: the rows written before it are missing or changed' '$c'"
c=$(damaged badrows)
f=$(ls "$c"/.timeseries.tsv.*)
sed -i '3s/^0/1/; 3s/\t[0-9]/\t9/' "$f"
check "a checkpoint whose rows were changed" "refused x 'badrows/checkpoint.dsmc: the rows written before it are missing or changed' '$c'"
c=$(damaged stale)
printf '# another run\n' >"$c/scene.ini"
check "a scene.ini put there after the checkpoint" "refused x 'stale/scene.ini: changed since the checkpoint' '$c'"
# a weighted run's checkpoint (its particles and batch-means errors after the snapshot)
start "$scenes/tail-maxwell-1d.ini" "$tmp/wk" $tw
killed "$tmp/wk"
wsize=$(wc -c <"$tmp/wk/checkpoint.dsmc")
cp -a "$tmp/wk" "$tmp/wflip"
printf 'X' | dd of="$tmp/wflip/checkpoint.dsmc" bs=1 seek=$((wsize - 40)) conv=notrunc 2>/dev/null
check "a weighted checkpoint with a changed byte in its last record" \
  "refused x 'wflip/checkpoint.dsmc: corrupt or truncated: CRC-32' '$tmp/wflip'"
cp -a "$tmp/wk" "$tmp/wtrunc"
head -c $((wsize - 100)) "$tmp/wk/checkpoint.dsmc" >"$tmp/wtrunc/checkpoint.dsmc"
check "a weighted checkpoint cut short" "refused x 'wtrunc/checkpoint.dsmc: corrupt or truncated' '$tmp/wtrunc'"
d="$tmp/k" # start() set it to the weighted run's folder
# what a kill in the middle of writing a checkpoint leaves
: >"$d/.checkpoint.dsmc.AbC123"
check "the killed run itself still resumes to the same files" \
  "$dsmc resume '$d' >/dev/null 2>&1 && cmp -s '$tmp/fc.ref/timeseries.tsv' '$d/timeseries.tsv'"
check "and the temporary of a killed checkpoint write is gone with the rest" "finished '$d'"
$dsmc resume >"$tmp/out" 2>&1
check "dsmc resume without a folder: one line, rc 2" \
  "[ $? -eq 2 ] && grep -q '^dsmc: resume: no output folder given' '$tmp/out'"
$dsmc resume "$d" system.seed=2 >"$tmp/out" 2>&1
check "dsmc resume with a scene override: one line, rc 2" \
  "[ $? -eq 2 ] && grep -q \"^dsmc: resume: unexpected argument 'system.seed=2'\" '$tmp/out'"

# ---- 5. a run started with --force goes on past the limits when resumed
d="$tmp/force"
start "$fc" "$d" run.collisions=1e15 observe.every=1 --force run.checkpoint_every=1
killed "$d"
tmpname=$(hidden "$d" | grep '^\.timeseries\.tsv\.')
$dsmc resume "$d" >"$tmp/out" 2>&1 &
pid=$!
wait_for "[ ! -e '$d/$tmpname' ]" $pid
stop $pid INT
show "$tmp/out"
check "a --force run (1e15 collisions) resumes without --force and checkpoints; SIGINT: rc 130" \
  "[ $rc -eq 130 ] && grep -q '^status	interrupted' '$d/run.tsv' && [ -e '$d/checkpoint.dsmc' ]"

# ---- 6. a stale checkpoint does not outlive a new run; bad values
d="$tmp/reuse"
start "$fc" "$d"
killed "$d"
$dsmc run "$fc" -o "$d" run.checkpoint_every=0 run.collisions=1 >/dev/null 2>&1
check "a new run in a killed run's folder removes its checkpoint and rows" \
  "[ ! -e '$d/checkpoint.dsmc' ] && [ -z \"\$(hidden '$d')\" ] && [ -s '$d/timeseries.tsv' ]"
$dsmc check "$fc" run.checkpoint_every=2.5 >"$tmp/out" 2>&1
check "run.checkpoint_every = 2.5 is refused by name (rc 2)" \
  "[ $? -eq 2 ] && grep -q 'run.checkpoint_every = 2.5 must be a whole number' '$tmp/out'"
$dsmc check "$fc" run.checkpoint_every=-1 >"$tmp/out" 2>&1
check "run.checkpoint_every = -1 is refused (rc 2)" "[ $? -eq 2 ] && grep -q 'checkpoint_every' '$tmp/out'"
echo "1..$n"
