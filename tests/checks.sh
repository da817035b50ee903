# Shared by the shell tests (sourced): count checks, print failures, finish with a summary.
#   check 'SHELL CONDITION' "message if it fails";  ok;  bad "message";  finish (last line)
fails=0; passes=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }
check() { if eval "$1"; then ok; else bad "$2"; fi; }
finish() { echo "$passes passed, $fails failed"; [ $fails -eq 0 ]; }
