#!/usr/bin/env bash
# Instructions per auvdive_step (callgrind) and stack per step (painting) for every controller
# and basis preset; the table of docs/c-abi.md. Needs valgrind. Run from the workspace root:
#   crates/capi/step_cost.sh [TARGET_DIR]
set -euo pipefail
target=${1:-${CARGO_TARGET_DIR:-target}}
cargo build --release -p auvdive-capi --example step_cost >&2
bin="$target/release/examples/step_cost"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
n=1000
ir() { # total Ir of a callgrind run: ir OUTFILE
  grep -E '^(summary|totals):' "$1" | tail -1 | awk '{print $2}'
}
printf '| controller | Ir/step, inside auvdive_step | Ir/step, (N=%d − N=0)/N | stack [B] |\n|---|---:|---:|---:|\n' "$n"
for c in nn:paper-69:paper nn:unique-34:paper nn:diving:paper \
         nn:paper-69:complete nn:unique-34:complete nn:diving:complete \
         depth-pid pvs-autopilot nn-backstepping-robust sliding-mode backstepping; do
  valgrind --tool=callgrind --toggle-collect=auvdive_step --callgrind-out-file="$tmp/in" \
    "$bin" "$c" "$n" >/dev/null 2>&1
  valgrind --tool=callgrind --callgrind-out-file="$tmp/n" "$bin" "$c" "$n" >/dev/null 2>&1
  valgrind --tool=callgrind --callgrind-out-file="$tmp/z" "$bin" "$c" 0 >/dev/null 2>&1
  inside=$(( $(ir "$tmp/in") / n ))
  diff=$(( ( $(ir "$tmp/n") - $(ir "$tmp/z") ) / n ))
  stack=$("$bin" "$c" --stack | sed -E 's/.*stack ([0-9]+) bytes.*/\1/')
  printf '| `%s` | %d | %d | %d |\n' "$c" "$inside" "$diff" "$stack"
done
