#!/bin/sh
# Builds docs/validation.md from the per-area records in docs/validation/*.md (each area's
# engineers keep their own; this file is what a reader opens). Run after editing a record.
set -eu
cd "$(dirname "$0")/.."
out=docs/validation.md
{
  echo "# Validation"
  echo
  echo "Every numerical result of the toolkit is checked against something independent: a closed"
  echo "form, a published table, an invariant, or a second method in this code base. One row per"
  echo "validation case: what is checked, the independent reference, the tolerance, the error"
  echo "achieved, and the test that checks it (a GoogleTest name; run it with"
  echo "\`ctest --test-dir build -R <name>\`). Studies that reproduce thesis results say how they"
  echo "compare and why they differ."
  echo
  echo "This page is assembled by \`scripts/assemble-validation.sh\` from the per-area records in"
  echo "\`docs/validation/\`:"
  echo
  for f in infrastructure material model coupling floquet harmonic avc_simulation hinf control chapter3 config1 optimize design python; do
    [ -f docs/validation/$f.md ] && echo "- [$f](validation/$f.md)"
  done
  for f in infrastructure material model coupling floquet harmonic avc_simulation hinf control chapter3 config1 optimize design python; do
    [ -f docs/validation/$f.md ] || continue
    echo
    echo "---"
    echo
    # Demote the area's headings one level so the page has a single title.
    sed -e 's/^#/##/' \
        -e 's#](\.\./#](#g' docs/validation/$f.md
  done
} > $out
echo "wrote $out"
