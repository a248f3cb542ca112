#!/usr/bin/env bash
# scripts/demo.sh — the Curbside demo (`./curbside demo` calls it): curbsided with the default
# model, two simulated vehicles replaying synthetic PSI-format scenes as the raw per-frame
# observations a live vehicle sends (boxes, speed, descriptions; the service computes the
# features), and the planner's live view
# (a table on a TTY, JSON lines otherwise), then a summary, and the planner's decisions on the
# frames replayed scored against the scenes' truth beside the offline answers of the same windows
# (curbside-eval-live, docs/planning.md "Live scoring"). Loopback only; stops everything it
# started (about 45 s) and exits 0 on success.
#   scripts/demo.sh [BUNDLE_DIR]        (or CURBSIDE_MODEL=BUNDLE_DIR; default model/default)
# Environment: CURBSIDE_BUILD_DIR (default ./build), CURBSIDE_DDS_DOMAIN (default 42),
# CURBSIDE_DEMO_SECONDS (replay length, default 15).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${CURBSIDE_BUILD_DIR:-$ROOT/build}/bin"
SECONDS_REPLAY="${CURBSIDE_DEMO_SECONDS:-15}"
export SKIP_DEFAULT_XML=1
export CURBSIDE_DDS_PROFILE="$ROOT/deploy/profiles/loopback.xml"
export CURBSIDE_REQUIRE_LOOPBACK=1
export CURBSIDE_DDS_DOMAIN="${CURBSIDE_DDS_DOMAIN:-42}"

say() { if [[ -t 2 ]]; then printf '\033[1m[demo]\033[0m %s\n' "$*" >&2; else printf '[demo] %s\n' "$*" >&2; fi; }
loud() { if [[ -t 2 ]]; then printf '\033[1;33m[demo] NOTE: %s\033[0m\n' "$*" >&2; else printf '[demo] NOTE: %s\n' "$*" >&2; fi; }

for tool in curbsided curbside-synth curbside-replay curbside-planner curbside-demo-bundle; do
  [[ -x "$BIN/$tool" ]] || { echo "demo: $BIN/$tool is not built (run ./curbside build)" >&2; exit 1; }
done

WORK="$(mktemp -d "${TMPDIR:-/tmp}/curbside-demo.XXXXXX")"
PIDS=()
cleanup() {
  local pid
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM

wait_for() {  # wait_for FILE TEXT SECONDS
  local i
  for i in $(seq $(( $3 * 10 ))); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  return 1
}

say "synthetic PSI-format scenes (curbside-synth --preset tiny) into $WORK/scenes"
"$BIN/curbside-synth" --preset tiny --seed 11 --out "$WORK/scenes" >"$WORK/synth.log" 2>&1 || { cat "$WORK/synth.log" >&2; exit 1; }

MODEL="${1:-${CURBSIDE_MODEL:-$ROOT/model/default}}"
if [[ ! -f "$MODEL/model.json" ]]; then
  loud "no trained bundle at $MODEL: using a RANDOM-WEIGHTS demo bundle (curbside-demo-bundle),"
  loud "with the real feature schema and an extractor fitted on these scenes. Its predictions are"
  loud "meaningless; the pipeline, policy and timings are real. Pass a trained bundle to see real ones."
  MODEL="$WORK/demo-bundle"
  "$BIN/curbside-demo-bundle" --data "$WORK/scenes" --out "$MODEL" >"$WORK/bundle.log" 2>&1 || { cat "$WORK/bundle.log" >&2; exit 1; }
fi
say "model: $MODEL"

say "starting curbsided (2 workers) on domain $CURBSIDE_DDS_DOMAIN, loopback only"
"$BIN/curbsided" --model "$MODEL" --perception-model "$ROOT/model/perception-only" --workers 2 --instance-id curbside-demo >"$WORK/curbsided.log" 2>&1 &
PIDS+=($!)
SVC=$!
wait_for "$WORK/curbsided.log" "curbsided: READY" 30 || { cat "$WORK/curbsided.log" >&2; exit 1; }

say "starting the planner; then two vehicles stream the test scenes' observations at 30 fps for ${SECONDS_REPLAY} s"
"$BIN/curbside-planner" --model "$MODEL" --duration-s $(( SECONDS_REPLAY + 40 )) 2>"$WORK/planner.err" &
PLANNER=$!
PIDS+=($PLANNER)
# A second planner logs the same decisions as JSON lines for the scorer.
"$BIN/curbside-planner" --model "$MODEL" --format json --duration-s $(( SECONDS_REPLAY + 40 )) \
  >"$WORK/planner.jsonl" 2>"$WORK/planner-log.err" &
LOGGER=$!
PIDS+=($LOGGER)
wait_for "$WORK/planner.err" "service matched" 30 || { cat "$WORK/planner.err" >&2; exit 1; }
wait_for "$WORK/planner-log.err" "service matched" 30 || { cat "$WORK/planner-log.err" >&2; exit 1; }

"$BIN/curbside-replay" --observations --data "$WORK/scenes" --split test --vehicles 2 --loop \
  --duration-s "$SECONDS_REPLAY" --manifest "$WORK/manifest.csv" >"$WORK/replay.log" 2>&1 &
REPLAY=$!
PIDS+=($REPLAY)
rc=0
wait "$REPLAY" || rc=$?
sleep 1.5   # the last answers arrive; then the planner sees the vehicles go stale (fallback YIELD)
kill -TERM "$PLANNER" "$LOGGER" 2>/dev/null || true
wait "$PLANNER" || rc=$?
wait "$LOGGER" || rc=$?
kill -TERM "$SVC" 2>/dev/null || true
wait "$SVC" || rc=$?
echo >&2
grep -v '^replay: .* s$' "$WORK/replay.log" >&2 || true
grep 'planner summary' "$WORK/planner.err" >&2 || true
say "curbsided: $(tail -n 1 "$WORK/curbsided.log")"

# The scorer's summary for the frames replayed: the same windows' offline answers, then the
# planner's logged decisions against the scenes' truth (docs/planning.md, "Live scoring").
if [[ $rc -eq 0 && -x "$BIN/curbside-eval-live" ]]; then
  say "scoring the planner's decisions on the replayed frames (curbside-eval-live)"
  if "$BIN/curbside-data" extract "$WORK/scenes" --out "$WORK/features" --splits test --state "$MODEL" \
       >"$WORK/extract.log" 2>&1 &&
     "$BIN/curbside-infer" --model "$MODEL" --input "$WORK/features" --output "$WORK/infer.csv" >"$WORK/infer.log" 2>&1 &&
     "$BIN/curbside-eval-live" --features "$WORK/features" --predictions "$WORK/infer.csv" --model "$MODEL" \
       --planner-log "$WORK/planner.jsonl" --manifest "$WORK/manifest.csv" >"$WORK/score.md" 2>&1; then
    # The outcome counts, the comparison with offline, and the measures over every group.
    grep -E '^(Live scoring|Answered windows)' "$WORK/score.md" >&2 || true
    awk '/^\*\*all\*\*/ { on = 1 } on && /^\|/ { print }' "$WORK/score.md" >&2
  else
    cat "$WORK/extract.log" "$WORK/infer.log" "$WORK/score.md" 2>/dev/null >&2 || true
    say "scoring FAILED"
    rc=1
  fi
fi
if [[ $rc -eq 0 ]]; then say "done"; else say "FAILED (exit $rc)"; fi
exit $rc
