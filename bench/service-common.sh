# Sourced by the service benchmarks (bench/service-end-to-end, bench/service-ab; security-latency
# for the profile only): the pieces they must run identically, so their numbers stay comparable
# (same profile, same service options, same engine reference, same find-max ramp).
#   source "$HERE/bench/service-common.sh"
#   bench_loopback_env "$HERE" 85
#   engine=$(bench_engine_alone "$BIN"); echo "$engine"; bench_set_find_max "$engine"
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
      printf "%s per_cpu_second=%.0f pedestrians_per_second=%.0f\n", $0, ips * k * $2 / $4, ips * k }'
}

# curbsided as every service benchmark runs it: 2 workers, max_batch 128, no deadline.
bench_start_curbsided() {
  "$1" --model "$2" --workers 2 --max-batch 128 --deadline-ms 0 --status-period-ms 500 2>"$3" &
  BENCH_SVC_PID=$!
}

# Maximum sustainable throughput: 10 x 20, +8 % per step of 3 s, until p99 > 50 ms or a frame is
# not OK; the same for a fleet, 100 x 20 (at camera rates a vehicle's frame period is far above
# one batch's time, so only the cores limit it, where the 10-vehicle ramp's short periods are
# close to one batch). Both start at 30 % of the engine alone on 2 threads (batch 64, from
# bench_engine_alone's lines), so 16 or 20 steps reach 95 % or 130 % of it on any machine: a fixed
# start of 100 Hz (20 k pedestrians/s) was 30 % of the engine on the Zen 5 VM and all of it on
# an AVX2-only one, whose first step then failed.
#   bench_set_find_max "$engine_lines"     # sets BENCH_FIND_MAX and BENCH_FIND_MAX_FLEET
bench_set_find_max() {
  local rate
  rate=$(grep -E '^BM_EngineInfer/64/' <<<"$1" | grep -o 'pedestrians_per_second=[0-9]*' | cut -d= -f2 || true)
  [[ -n "$rate" && "$rate" -gt 0 ]] || { echo "bench_set_find_max: no engine rate in: $1" >&2; return 1; }
  local start start_fleet
  start=$(awk -v r="$rate" 'BEGIN { printf "%.1f", 0.3 * r / 200 }')
  start_fleet=$(awk -v r="$rate" 'BEGIN { printf "%.1f", 0.3 * r / 2000 }')
  BENCH_FIND_MAX=(--vehicles 10 --pedestrians 20 --rate-hz "$start" --duration-s 3 --find-max --ramp 1.08 --max-steps 16 --p99-bound-us 50000)
  BENCH_FIND_MAX_FLEET=(--vehicles 100 --pedestrians 20 --rate-hz "$start_fleet" --duration-s 3 --find-max --ramp 1.08 --max-steps 20 --p99-bound-us 50000 --wait-match-s 30)
  echo "find-max starts at $start Hz (10 x 20) and $start_fleet Hz (100 x 20): 30 % of the engine's $rate pedestrians/s"
  # A steadier throughput reading than the ramp's last good step (one binary's find-max moved
  # 84.6-115.1 Hz in three rounds): 20 s at a fixed 70 % of the engine, pedestrians answered OK
  # per service CPU-second (bench_sustained_rate).
  BENCH_SUSTAINED=(--vehicles 10 --pedestrians 20 --rate-hz "$(awk -v r="$rate" 'BEGIN { printf "%.1f", 0.7 * r / 200 }')" --duration-s 20 --schedule spread)
}

# Reads a curbside-load log of a BENCH_SUSTAINED run: "<OK pedestrians/s> per CPU-second <n>".
bench_sustained_rate() {
  awk '/^service / {
      for (i = 1; i <= NF; ++i) {
        if ($i == "OK") ok = $(i + 1)
        if ($i == "peer") { cpu = $(i + 1); sub(/%;?$/, "", cpu) }
        if ($i ~ /^ped$/) peds = $(i - 1)
        if ($i ~ /^s:$/) secs = $(i - 1)
      }
      if (cpu > 0 && secs > 0) printf "%.0f pedestrians/s OK, %.0f per service CPU-second\n", ok * peds / secs, ok * peds / secs / (cpu / 100)
    }' "$1"
}
