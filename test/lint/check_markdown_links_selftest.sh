#!/usr/bin/env bash
# Self-test of check_markdown_links.py on a small tree in a temporary folder: it passes a tree whose links all
# resolve (files, folders, images, anchors by GitHub's rule, a repeated heading's -1, http(s), links inside code
# left alone, build/ left out), and fails, naming the link, on each of: a missing file, a missing anchor, a link
# out of the tree (to a file that exists there), an absolute path and a file: URL. Exits 2 on a missing path.
set -uo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
check=(python3 "$here/check_markdown_links.py")
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
good=$tmp/good
mkdir -p "$good/docs/figures" "$good/build/x" "$good/src"
echo '<svg xmlns="http://www.w3.org/2000/svg"/>' >"$good/docs/figures/plot.svg"
cat >"$good/README.md" <<'MD'
# Project

![a plot](docs/figures/plot.svg) and [the page](docs/page.md), [its options](docs/page.md#pat-sim-options-v2),
[the second one](docs/page.md#section-one-1), [a folder](src/), [here](#project), [web](https://example.org/x(y)).
<img src="docs/figures/plot.svg" alt="plot">

```
[inside a code block](missing.md)
```
and `[in a code span](missing.md)`.

[ref]: docs/page.md#section-one
MD
cat >"$good/docs/page.md" <<'MD'
# Page

## Section one
## Section one
## `pat-sim` options (v2)

Back to [the front](../README.md#project).
MD
echo '[ignored: build output](nowhere.md)' >"$good/build/x/notes.md"

out=$("${check[@]}" --root "$good" 2>&1)
status=$?
[[ $status -eq 0 ]] || { fail "exit status $status on the good tree, expected 0:"; echo "$out" >&2; }
echo "good tree: $out"

# Each broken link in a copy of the good tree: exit 1 and a report naming file, line and the problem.
echo 'the outside file' >"$tmp/outside.md"
expect_broken() {  # link, expected words of the report
  local link=$1 words=$2 tree=$tmp/bad
  rm -rf "$tree"
  cp -r "$good" "$tree"
  printf '\nSee [this](%s).\n' "$link" >>"$tree/docs/page.md"
  out=$("${check[@]}" --root "$tree" 2>/dev/null)
  status=$?
  if [[ $status -ne 1 ]]; then
    fail "exit status $status for the link '$link', expected 1"
  elif ! grep -q "^docs/page.md:9: $link: .*$words" <<<"$out"; then
    fail "the link '$link' was not reported as '$words': $out"
  else
    echo "broken link reported: $out"
  fi
}
expect_broken missing.md "no such file"
expect_broken ../README.md#no-such-heading "no heading with the anchor"
expect_broken '#section-one-2' "no heading with the anchor"
expect_broken ../../outside.md "outside the repository"
expect_broken /etc/hostname "absolute path"
expect_broken file:///etc/hostname "scheme"

"${check[@]}" --root "$good" "$tmp/does-not-exist" >/dev/null 2>&1
status=$?
[[ $status -eq 2 ]] || fail "exit status $status on a missing path, expected 2"

if [[ $failures -gt 0 ]]; then
  echo "check_markdown_links_selftest.sh: $failures failure(s)" >&2
  exit 1
fi
echo "check_markdown_links_selftest.sh: all checks passed"
