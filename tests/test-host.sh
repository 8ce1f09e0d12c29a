#!/bin/sh
# The embedding host program (examples/host.c) must build, run, agree with
# the exact cooling law of Maxwell molecules, and report a bad parameter
# with libdsmc's message and a nonzero exit status.  Run by `make check`
# from the top build directory, with DSMC_PLUGIN_PATH set by the harness.
host=./examples/host
echo "1..4"
if [ ! -x "$host" ]; then
  echo "not ok 1 - $host exists # build it with make"
  echo "not ok 2 - host output"
  echo "not ok 3 - host decay rate"
  echo "not ok 4 - host error path"
  exit 0
fi
out=$("$host" 2>&1)
rc=$?
if [ "$rc" -eq 0 ]; then echo "ok 1 - host exits with status 0"; else
  echo "not ok 1 - host exits with status 0 (got $rc)"; echo "$out" | sed 's/^/# /'; fi
# 11 data rows (0..10 collisions per particle), <c^2> = d/2 in every row
rows=$(echo "$out" | awk '!/^#/ && NF == 7 && $7 + 0 == 1.5 { n++ } END { print n + 0 }')
if [ "$rows" -eq 11 ]; then echo "ok 2 - 11 rows with <c^2> = 3/2"; else
  echo "not ok 2 - 11 rows with <c^2> = 3/2 (got $rows)"; fi
line=$(echo "$out" | grep '^decay rate:')
echo "# $line"
if echo "$line" | awk '{ e = $NF; if (e < 0) e = -e; exit !(e < 0.02) }'; then
  echo "ok 3 - decay rate within 2% of lambda_2 N/(N-1)"; else
  echo "not ok 3 - decay rate within 2% of lambda_2 N/(N-1)"; fi
err=$("$host" kernel.alpha=2 2>&1)
rc=$?
echo "# $err"
if [ "$rc" -ne 0 ] && echo "$err" | grep -q 'outside its range'; then
  echo "ok 4 - out-of-range override: status $rc and the library's message"; else
  echo "not ok 4 - out-of-range override: status $rc and the library's message"; fi
