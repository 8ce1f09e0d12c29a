#!/bin/sh
# LOG_DRIVER for `make check`: runs build-aux/tap-driver.sh (its arguments
# unchanged) and shows, as each test program ends, one line with its result
# and counts instead of one line per check; failing checks are still shown
# one by one.  The full output stays in the program's .log file.
name=? trs=
prev=
for a in "$@"; do
  case $prev in --test-name) name=$a ;; --trs-file) trs=$a ;; esac
  prev=$a
done
tmp=${trs:-/tmp/tap-progress-$$}.out
"$@" >"$tmp"
rc=$?
# every result line except plain passes (colour codes allowed before them)
grep -v -E '^(.\[[0-9;]*m)?(PASS|XFAIL)(.\[[0-9;]*m)?:' "$tmp"
rm -f "$tmp"
if [ -n "$trs" ] && [ -f "$trs" ]; then
  awk -v name="$name" '
    /^:test-result:/ { n[$2]++; all++ }
    END {
      bad = n["FAIL"] + n["ERROR"] + n["XPASS"]
      r = bad ? "FAIL" : (all && n["SKIP"] == all) ? "SKIP" : "PASS"
      printf "%s: %s (%d checks", r, name, all
      if (bad) printf ", %d failed", bad
      if (n["SKIP"]) printf ", %d skipped", n["SKIP"]
      print ")"
    }' "$trs"
fi
exit $rc
