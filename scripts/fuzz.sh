#!/usr/bin/env bash
# Runs each libFuzzer harness of build-fuzz/ for SECONDS (first argument), reading its seed corpus
# (tests/fuzz/corpus/<name>) and writing new inputs to a scratch folder, so the seeds in git stay
# the hand-picked ones.
# A finding (crash-*, timeout-*, oom-*, leak-*) is left in build-fuzz/findings/ and fails.
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-300}
findings=build-fuzz/findings
mkdir -p "$findings"
status=0
# -max_len: a checkpoint seed of a small chain is a few KB (the others need far less).
for name in chain_file options checkpoint spec; do
  max_len=4096
  [ "$name" = checkpoint ] && max_len=16384
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
  log=build-fuzz/fuzz_$name.log
  echo "fuzz_$name: $seconds s (log: $log)"
  # -timeout: any one input taking over 10 s is a hang; -rss_limit_mb: a runaway allocation.
  if ! build-fuzz/fuzz_$name -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
       -max_len="$max_len" -artifact_prefix="$findings/" -print_final_stats=1 \
       "$work" "tests/fuzz/corpus/$name" >"$log" 2>&1; then
    echo "fuzz_$name: FINDING, see $log and $findings/" >&2
    grep -a -E "ERROR|SUMMARY|Test unit written" "$log" >&2 || true
    status=1
  fi
  grep -a -E "^stat::number_of_executed_units|^Done" "$log" || true
  rm -rf "$work"
  trap - EXIT
done
exit $status
