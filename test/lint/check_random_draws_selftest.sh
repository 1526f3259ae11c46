#!/usr/bin/env bash
# Self-test of check_random_draws.sh: it fails on fixtures/random_draws_bad.cpp reporting exactly the statements
# marked "// BAD" (at their first line), passes fixtures/random_draws_good.cpp (comments, literals, control heads,
# lambdas and functions that do not draw from outside), leaves out only lint/fixtures/ when given a folder, and
# exits 2 on a path that does not exist.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
check=$here/check_random_draws.sh
bad=$here/fixtures/random_draws_bad.cpp
good=$here/fixtures/random_draws_good.cpp
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

out=$("$check" "$bad" 2>/dev/null)
status=$?
[[ $status -eq 1 ]] || fail "exit status $status on the bad fixture, expected 1"
expected=$(grep -n '// BAD' "$bad" | cut -d: -f1)
reported=$(sed -n "s|^$bad:\([0-9]*\): .*|\1|p" <<<"$out")
if [[ "$expected" != "$reported" ]]; then
  fail "the bad fixture's report differs from its BAD lines (< expected, > reported):"
  diff <(echo "$expected") <(echo "$reported") >&2
else
  echo "bad fixture: the $(wc -l <<<"$reported") statements marked BAD reported, nothing else"
fi

out=$("$check" "$good" 2>&1)
status=$?
[[ $status -eq 0 ]] || { fail "exit status $status on the good fixture, expected 0:"; echo "$out" >&2; }
echo "good fixture: $out"

# A folder: lint/fixtures/ is left out, the rest is checked.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/tree/lint/fixtures" "$tmp/tree/src"
cp "$bad" "$tmp/tree/lint/fixtures/"
cp "$good" "$tmp/tree/src/"
"$check" "$tmp/tree" >/dev/null 2>&1 || fail "a folder whose only bad file is under lint/fixtures/ did not pass"
cp "$bad" "$tmp/tree/src/"
"$check" "$tmp/tree" >/dev/null 2>&1 && fail "a folder with a bad file outside lint/fixtures/ passed"

"$check" "$tmp/does-not-exist" >/dev/null 2>&1
status=$?
[[ $status -eq 2 ]] || fail "exit status $status on a missing path, expected 2"

if [[ $failures -gt 0 ]]; then
  echo "check_random_draws_selftest.sh: $failures failure(s)" >&2
  exit 1
fi
echo "check_random_draws_selftest.sh: all checks passed"
