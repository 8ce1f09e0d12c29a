# TAP helpers shared by the shell tests (sourced, not run): each check
# prints one numbered "ok"/"not ok" line, which tests/tap-progress.sh and
# automake's TAP driver count.
#   check DESCRIPTION TEST   evals TEST, ok if it holds
#   ok / notok / skip DESCRIPTION
#   show FILE                FILE's lines as TAP comments (diagnostics)
#   hidden DIR               the hidden files (temporaries) left in DIR
n=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
notok() { n=$((n + 1)); echo "not ok $n - $1"; }
skip() { n=$((n + 1)); echo "ok $n - # SKIP $1"; }
check() { if eval "$2"; then ok "$1"; else notok "$1"; fi; }
show() { sed 's/^/# /' "$1"; }
hidden() { ls -A "$1" 2>/dev/null | grep '^\.'; }
