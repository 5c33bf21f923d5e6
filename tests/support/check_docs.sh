#!/usr/bin/env bash
# The documentation keeps up with the code:
# - every reference to the paper's equations gives its printed number ("paper eq. 29"), never a
#   LaTeX label that a reader of the published paper cannot find ("paper eq. Bvariance");
# - docs/development.md's layout table lists every folder of src/;
# - docs/performance.md gives current figures, not a lab notebook of changes.
# Usage: check_docs.sh SOURCE_DIR
set -uo pipefail
cd "$1" || exit 1
status=0
labels=$(git grep -n -I -E "paper eqs?\. +\(?[A-Za-z][A-Za-z0-9_:-]*\)?" -- ':!tests/support/check_docs.sh' 2> /dev/null ||
  grep -rn -I -E "paper eqs?\. +\(?[A-Za-z][A-Za-z0-9_:-]*\)?" src include tests python docs README.md --exclude=check_docs.sh)
if [ -n "$labels" ]; then
  echo "FAIL paper equations cited by label, not by number:"
  echo "$labels" | sed 's/^/    /'
  status=1
fi
for dir in src/*/; do
  name=$(basename "$dir")
  grep -q -E "^\| ([^|]*, )?\`$name/\`" docs/development.md || { echo "FAIL docs/development.md does not list src/$name/"; status=1; }
done
notebook=$(grep -n -i -E "this change|previous binary|the old binary|this stop|last stop" docs/performance.md)
if [ -n "$notebook" ]; then
  echo "FAIL docs/performance.md reads as a lab notebook:"
  echo "$notebook" | sed 's/^/    /'
  status=1
fi
[ "$status" -ne 0 ] || echo "check_docs: equation references, module list and performance notes are current"
exit "$status"
