#!/usr/bin/env bash
# Regenerates docs/benchmark.csv and the tables of docs/PERFORMANCE.md (between
# its "benchmark tables" markers) from one run of the benchmark example.
# Arguments go to the benchmark, e.g. `bash docs/benchmark.sh --budget 4`.
set -euo pipefail
cd "$(dirname "$0")/.."
cargo build --release --example benchmark
benchmark="${CARGO_TARGET_DIR:-target}/release/examples/benchmark"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
"$benchmark" --markdown "$work/tables.md" "$@" >"$work/benchmark.csv"
{
    echo "# $(date -u +%Y-%m-%d): \`bash docs/benchmark.sh $*\`"
    cat "$work/benchmark.csv"
} >docs/benchmark.csv
begin='<!-- benchmark tables: made by docs/benchmark.sh -->'
end='<!-- end of the benchmark tables -->'
grep -qF "$begin" docs/PERFORMANCE.md || { echo "docs/PERFORMANCE.md has no \"$begin\" marker"; exit 1; }
awk -v begin="$begin" -v end="$end" -v tables="$work/tables.md" '
    $0 == begin { print; print ""; while ((getline line < tables) > 0) print line; print ""; skipping = 1; next }
    $0 == end { skipping = 0 }
    !skipping { print }
' docs/PERFORMANCE.md >"$work/PERFORMANCE.md"
cp "$work/PERFORMANCE.md" docs/PERFORMANCE.md
echo "docs/benchmark.csv and the tables of docs/PERFORMANCE.md regenerated"
