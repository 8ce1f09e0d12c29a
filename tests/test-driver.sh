#!/bin/sh
# The dsmc driver as a user meets it: every example scene validates, a short
# run writes both TSV files with headers and no NaN/Inf, `plugins` lists the
# eight built-ins, `theory` and the post-run report give the seed's b, and a
# broken scene fails with status != 0 and a message naming file:line.
# Run by `make check` from the top build directory.
dsmc=./examples/dsmc/dsmc
scenes=${DSMC_SCENES:-examples/scenes}
tmp=${TMPDIR:-/tmp}/dsmc-driver-$$
. "$(dirname "$0")/tap.sh"
mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT

for s in "$scenes"/*.ini; do
  check "dsmc check $(basename "$s")" "$dsmc check '$s' >/dev/null 2>'$tmp/err'"
done

$dsmc run "$scenes/demo-hcs-disks.ini" -o "$tmp/demo" system.particles=2000 run.collisions=5 \
  observe.hist_from=1 >"$tmp/run.out" 2>&1
check "dsmc run demo (2000 particles, 5 collisions) exits 0" "[ $? -eq 0 ]"
check "timeseries.tsv starts with its header" "head -1 '$tmp/demo/timeseries.tsv' | grep -q '^t	collisions	T	log_v0'"
check "histogram.tsv starts with its header" "head -1 '$tmp/demo/histogram.tsv' | grep -q '^c_lo	c_hi	c	f	f_err	count'"
check "no nan or inf in the output" "! grep -qiE 'nan|inf' '$tmp/demo/timeseries.tsv' '$tmp/demo/histogram.tsv'"
check "timeseries has one row per collision per particle (6 rows)" "[ \$(tail -n +2 '$tmp/demo/timeseries.tsv' | wc -l) -eq 6 ]"
check "no temporary file is left" "[ -z \"\$(ls -A '$tmp/demo' | grep -v -e '^timeseries.tsv$' -e '^histogram.tsv$' -e '^scene.ini$' -e '^run.tsv$')\" ]"
check "the run reports the monitor and the prediction" "grep -q '^stability: ' '$tmp/run.out' && grep -q '^predicted: free cooling' '$tmp/run.out'"

$dsmc plugins >"$tmp/plugins" 2>&1
for p in hard maxwell soft custom wn nf gaussian source; do
  check "dsmc plugins lists $p" "grep -q '^$p (' '$tmp/plugins'"
done

$dsmc theory "$scenes/wn-hard-2d.ini" >"$tmp/theory" 2>&1
check "dsmc theory: b_WN = 1.5 for hard disks" "grep -q 'b_WN = 1 + nu/2 = 1.5: stable' '$tmp/theory'"
check "dsmc theory: chi_WN prediction -0.2167 with the seed's -0.2833 beside it" \
  "grep -q '^  chi = -0.2166666667   \[large-c analysis' '$tmp/theory' && grep -q '^  chi = -0.2833333333 is the seed' '$tmp/theory'"
check "dsmc theory: Sonine a2 for WN hard disks" "grep -q '^  a2 = 0.0356347 ' '$tmp/theory'"
$dsmc theory "$scenes/demo-hcs-disks.ini" >"$tmp/theory-hcs" 2>&1
check "dsmc theory: Sonine a2 of the cooling state (demo)" "grep -q '^  a2 = -0.0219393 ' '$tmp/theory-hcs'"
check "dsmc theory output names no notes outside the project" "! grep -qE 'physics[.]md|DESIGN[.]md' '$tmp/theory' '$tmp/theory-hcs'"

printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\nalpah = 0.5\n[run]\ncollisions = 1\n' >"$tmp/bad.ini"
$dsmc run "$tmp/bad.ini" -o "$tmp/bad" >"$tmp/bad.out" 2>&1
rc=$?
sed 's/^/# /' "$tmp/bad.out"
check "a misspelt key fails with status != 0" "[ $rc -ne 0 ]"
check "and names file:line and the key" "grep -q 'bad.ini:5: unknown key .alpah.' '$tmp/bad.out'"
check "and writes no output folder" "[ ! -e '$tmp/bad' ]"

$dsmc run "$tmp/missing.ini" >"$tmp/missing.out" 2>&1
rc=$?
check "a missing scene file fails and names the path" "[ $rc -ne 0 ] && grep -q 'missing.ini: cannot open' '$tmp/missing.out'"

# ---- values in messages: enough digits to show why, subnormals are numbers
printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\nalpha = 0.8\n[forcing wn]\nD = 0.1\n[run]\ncollisions = 2\ndt_collisions = 0.1\n' >"$tmp/m.ini"
said() { # override, expected text (fixed string): dsmc check refuses it saying so
  $dsmc check "$tmp/m.ini" "$1" >"$tmp/said" 2>&1
  rc=$?
  show "$tmp/said"
  [ $rc -eq 2 ] && grep -qF "$2" "$tmp/said"
}
check "alpha = 1.0000001 is shown with its digits, outside [0, 1]" \
  "said hard.alpha=1.0000001 'hard.alpha = 1.0000001 is outside its range [0, 1]'"
check "dim = 2.0000001 is shown with its digits, not an integer" \
  "said system.dim=2.0000001 'system.dim = 2.0000001 must be an integer'"
check "a subnormal below a key's range is out of range and said subnormal" \
  "said hard.alpha=-1e-320 'hard.alpha = -1e-320 (subnormal) is outside its range [0, 1]'"
check "a value below every double is refused as such, not as not finite" \
  "said hard.alpha=1e-400 \"hard.alpha = '1e-400' is too small to be a double\""
$dsmc check "$tmp/m.ini" hard.alpha=1e-320 >"$tmp/said" 2>&1
check "a subnormal inside a key's range is accepted (alpha = 1e-320)" "[ $? -eq 0 ] && grep -q 'scene is valid' '$tmp/said'"
check "an exact flow's estimate says its particle updates without '0 forcing sub-steps'" \
  "grep -q 'particle updates by the forcing.s exact flow' '$tmp/said' && ! grep -q ' 0 forcing sub-steps' '$tmp/said'"
printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\nalpha = 0.8\0junk\n[run]\ncollisions = 2\n' >"$tmp/nul.ini"
$dsmc check "$tmp/nul.ini" >"$tmp/said" 2>&1
rc=$?
show "$tmp/said"
check "a NUL byte in a scene line is refused with file:line (rc 2)" \
  "[ $rc -eq 2 ] && grep -q 'nul.ini:5: a NUL byte in the line' '$tmp/said'"
printf '[system]\ndim = 2\nparticles = 100\n[kernel hard]\n[run]\ncollisions = 2\n[observe]\npair_moments = 1\npairs = 1000.7\n' >"$tmp/pairs.ini"
$dsmc check "$tmp/pairs.ini" >"$tmp/said" 2>&1
rc=$?
show "$tmp/said"
check "observe.pairs = 1000.7 is refused as not an integer, with file:line (rc 2)" \
  "[ $rc -eq 2 ] && grep -q 'pairs.ini:9: observe.pairs = 1000.7 must be an integer' '$tmp/said'"
long=$tmp/$(printf '%04000d' 0)
$dsmc ensemble "$tmp/pairs.ini" -o "$long" --replicas 1 >"$tmp/said" 2>&1
rc=$?
check "dsmc ensemble -o with a too long folder name: the reason, no usage text (rc 2)" \
  "[ $rc -eq 2 ] && grep -q 'characters long, over the limit' '$tmp/said' && ! grep -q '^usage:' '$tmp/said'"
echo "1..$n"
