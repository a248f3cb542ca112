# Sourced by the service benchmarks (bench/service-end-to-end, bench/service-ab; security-latency
# for the profile only): the pieces they must run identically, so their numbers stay comparable
# (same profile, same service options, same engine reference, same find-max ramp).
#   source "$HERE/bench/service-common.sh"
#   bench_loopback_env "$HERE" 85; bench_engine_alone "$BIN"
#   bench_start_curbsided "$BIN/curbsided" "$MODEL" "$OUT/curbsided.log"   # sets BENCH_SVC_PID
#   "$BIN/curbside-load" ... "${BENCH_FIND_MAX[@]}" --schedule spread

# Loopback only: the project's loopback profile, and a refusal of any other address.
bench_loopback_env() {
  export SKIP_DEFAULT_XML=1 CURBSIDE_DDS_PROFILE="$1/deploy/profiles/loopback.xml" CURBSIDE_REQUIRE_LOOPBACK=1
  export CURBSIDE_DDS_DOMAIN=$2
}

# The engine alone on the same 2 cores: the reference of issue 6's throughput target. Each line
# gains per_cpu_second = items_per_second x wall / CPU time (Google Benchmark's CPU column sums
# both threads), the reference for curbside-load's "pedestrians answered per peer CPU-second".
bench_engine_alone() {
  "$1/curbside-bench-engine" --benchmark_filter='BM_EngineInfer/(64|128)/real_time/threads:2$' --benchmark_min_time=2 2>/dev/null |
    grep -E '^BM_' | awk '{
      ips = ""; for (i = 1; i <= NF; ++i) if ($i ~ /^items_per_second=/) ips = $i
      sub(/^items_per_second=/, "", ips); k = (ips ~ /k\/s$/) ? 1e3 : (ips ~ /M\/s$/) ? 1e6 : 1; sub(/[kM]?\/s$/, "", ips)
      printf "%s per_cpu_second=%.0f\n", $0, ips * k * $2 / $4 }'
}

# curbsided as every service benchmark runs it: 2 workers, max_batch 128, no deadline.
bench_start_curbsided() {
  "$1" --model "$2" --workers 2 --max-batch 128 --deadline-ms 0 --status-period-ms 500 2>"$3" &
  BENCH_SVC_PID=$!
}

# Maximum sustainable throughput: 10 x 20 from 100 Hz, +8 % per step, until p99 > 50 ms or a frame
# is not OK.
BENCH_FIND_MAX=(--vehicles 10 --pedestrians 20 --rate-hz 100 --duration-s 3 --find-max --ramp 1.08 --max-steps 16 --p99-bound-us 50000)
# The same for a fleet: 100 x 20 from 10 Hz (20 k pedestrians/s), +8 % per step. At camera rates a
# vehicle's frame period (>= 25 ms up to 40 Hz) is far above one batch's time, so only the cores
# limit it, where the 10-vehicle ramp's 5 ms periods are close to one batch.
BENCH_FIND_MAX_FLEET=(--vehicles 100 --pedestrians 20 --rate-hz 10 --duration-s 3 --find-max --ramp 1.08 --max-steps 20 --p99-bound-us 50000 --wait-match-s 30)
