#!/usr/bin/env bash
# Reproduces the DEM speed figures (issue 9) on this machine: ns per particle-step for the
# paper's system in the dilute (t = 1) and clustered (t = 380 snapshot) states at 1 and 2
# threads, the memory floor, the scaling with N, and the whole paper run's wall time.
# Run on a quiet machine: two vCPUs here may be hyperthreads of one core.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh release >/dev/null
bin=build/release/src/granshear
snap=out/bench-paper/snapshots/t=380.csv
if [ ! -f "$snap" ]; then
  echo "bench: paper run for the clustered state (t = 380, 1 thread)" >&2
  "$bin" dem configs/paper.toml --out out/bench-paper --force -q --set run.threads=1
fi
GRANSHEAR_LATE_SNAPSHOT=$snap build/release/bench/bench_dem --benchmark_repetitions=3 \
  --benchmark_report_aggregates_only=true --benchmark_filter='(run|floor|scaling)' 2>/dev/null |
  grep -E '_median|^Benchmark|^-' || true
for t in 1 2; do
  "$bin" dem configs/paper.toml --out "out/bench-paper-t$t" --force -q --set run.threads=$t \
    --set fields.enabled=false
  python3 -c "import json,sys; s=json.load(open('out/bench-paper-t$t/summary.json')); print('paper run t=380, threads=%d: %.1f s, %.2f ns per particle-step' % (s['threads'], s['wall_seconds'], s['ns_per_particle_step']))"
done
