#!/usr/bin/env bash
# run_fuzz_target.sh BINARY CORPUS DICT SCRATCH SECONDS [SEED]: one fixed-seed libFuzzer run
# from the stored corpus; new inputs go to SCRATCH, a finding to SCRATCH/crash-*, and the
# run's last status line (executions, coverage) is printed for docs/reliability.md.
set -euo pipefail
bin=$1 corpus=$2 dict=$3 scratch=$4 seconds=$5 seed=${6:-1}
rm -rf "$scratch" && mkdir -p "$scratch/new" "$scratch/findings"
log="$scratch/log.txt"
if ! "$bin" -seed="$seed" -max_total_time="$seconds" -dict="$dict" -max_len=65536 -timeout=20 -rss_limit_mb=4096 \
     -print_final_stats=1 -artifact_prefix="$scratch/findings/" "$scratch/new" "$corpus" >"$log" 2>&1; then
  tail -60 "$log"
  echo "FINDING: $(ls "$scratch/findings")" >&2
  exit 1
fi
grep -E "^stat::number_of_executed_units|^stat::peak_rss_mb|^#[0-9]+.*DONE" "$log" || tail -5 "$log"
