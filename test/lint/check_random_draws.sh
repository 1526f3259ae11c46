#!/usr/bin/env bash
# One random draw per statement.
#
# The operands of one C++ expression are evaluated in an order the compiler chooses: the arguments of a call or a
# constructor, the two sides of + or - (also when overloaded, as Eigen's are). GCC 12 evaluates a call's arguments
# last first, clang 14 first first, so `Eigen::Vector3d(u(rng), u(rng), u(rng))` is a different vector for the same
# seed under the two (the Release suite builds with GCC, the ASan suite with clang). So: a statement draws from a
# random engine at most once. Draw into named locals, one statement each, then build the object. (Braced lists,
# comma initialisers and declarator lists are sequenced left to right, but the rule is one draw per statement all
# the same: simple to follow and to check.)
#
# A draw: a random engine passed to a call (u(rng), randomVector(rng, 0.3), std::shuffle(b, e, rng)), an engine
# called (engine_()), or a call of a lambda or function that draws from an engine declared outside it (a lambda
# capturing rng; GaussianNoise::next, from its member engine). Engines: the names declared with a standard engine
# type (std::mt19937_64 and the others, aliases of them, template parameters named Rng, URBG, Engine, Generator).
# A statement: the text up to its ';', across lines, comments and literals left out; the head of an if/for/while/
# switch is a statement of its own (the condition is sequenced before the body).
#
# Usage: check_random_draws.sh [FILE_OR_FOLDER...]
#   Without arguments: the C++ sources of test/, firmware/, hal/, sim_host/ and codegen/ (test/lint/fixtures/,
#   which holds bad statements on purpose, left out). Prints each offending statement as file:line: statement and
#   exits 1 if there is one, 0 if not, 2 on a usage error. Needs bash, find, sort and awk (mawk or gawk).
# Run by ctest (label lint): test_lint_random_draws over the tree, test_lint_random_draws_selftest on the fixtures.
set -euo pipefail

here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
root=$(cd "$here/../.." && pwd)

paths=("$@")
if [[ ${#paths[@]} -eq 0 ]]; then
  cd "$root"
  paths=(test firmware hal sim_host codegen)
fi

files=()
for p in "${paths[@]}"; do
  if [[ -f $p ]]; then
    files+=("$p")
  elif [[ -d $p ]]; then
    while IFS= read -r f; do files+=("$f"); done < <(
      find "$p" -path '*/lint/fixtures' -prune -o -type f \( -name '*.cpp' -o -name '*.cc' -o -name '*.cxx' \
        -o -name '*.hpp' -o -name '*.hh' -o -name '*.hxx' -o -name '*.h' -o -name '*.ipp' -o -name '*.inl' \
        -o -name '*.tpp' \) -print | LC_ALL=C sort)
  else
    echo "check_random_draws.sh: no such file or folder: $p" >&2
    exit 2
  fi
done
if [[ ${#files[@]} -eq 0 ]]; then
  echo "check_random_draws.sh: no C++ files under: ${paths[*]}" >&2
  exit 2
fi

status=0
awk -f "$here/check_random_draws.awk" "${files[@]}" || status=$?
if [[ $status -eq 1 ]]; then
  echo "check_random_draws.sh: the statements above draw from a random engine more than once; the order of the" \
       "draws is the compiler's (GCC and clang differ). Draw into named locals, one statement each" \
       "(test/lint/check_random_draws.sh explains)." >&2
elif [[ $status -eq 0 ]]; then
  echo "check_random_draws.sh: ${#files[@]} files, no statement with two random draws"
fi
exit "$status"
