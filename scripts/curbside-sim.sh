#!/usr/bin/env bash
# scripts/curbside-sim.sh — live scoring (docs/planning.md, "Live scoring"): curbsided with a
# bundle on loopback, the planner logging JSON lines to a file, and curbside-replay --observations
# playing a split of a curbside-synth tree as N vehicles at its frame rate (real time unless
# --speed), through the service; then it stops them and scores the planner's log with
# curbside-eval-live beside the offline answers of the same windows (curbside-data extract with
# the bundle's state, then curbside-infer, through the same policy), with the counts of windows
# not answered in time. Every participant uses the loopback profile and a domain of its own.
# curbsided runs with model/perception-only beside the bundle, as the product does; with
# --perception-only the vehicles send no descriptions and no driving decisions, so that bundle
# answers them, and the offline answers are its own on perception-only windows.
#   scripts/curbside-sim.sh --data TREE [--vehicles 10] [--model BUNDLE] [--split test] \
#     [--perception-model BUNDLE] [--perception-only] \
#     [--workers 2] [--speed 1] [--work DIR] [--require-parity] [--features DIR --predictions CSV]
# --features/--predictions: the offline step's outputs from an earlier run (same tree and bundle).
# Environment: CURBSIDE_BUILD_DIR (default ./build), CURBSIDE_DDS_DOMAIN (default 44).
# Exit: 0 done; 1 a step failed (its log on stderr); 3 --require-parity and an answered window
# differs from offline.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BIN="${CURBSIDE_BUILD_DIR:-$ROOT/build}/bin"
export SKIP_DEFAULT_XML=1
export CURBSIDE_DDS_PROFILE="$ROOT/deploy/profiles/loopback.xml"
export CURBSIDE_REQUIRE_LOOPBACK=1
export CURBSIDE_DDS_DOMAIN="${CURBSIDE_DDS_DOMAIN:-44}"

DATA="" VEHICLES=10 MODEL="$ROOT/model/default" PERCEPTION_MODEL="$ROOT/model/perception-only" BARE=0 SPLIT=test WORKERS=2 SPEED=1 WORK="" PARITY=() FEATURES="" PRED=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --data) DATA="$2"; shift 2 ;;
    --vehicles) VEHICLES="$2"; shift 2 ;;
    --model) MODEL="$2"; shift 2 ;;
    --perception-model) PERCEPTION_MODEL="$2"; shift 2 ;;
    --perception-only) BARE=1; shift ;;
    --split) SPLIT="$2"; shift 2 ;;
    --workers) WORKERS="$2"; shift 2 ;;
    --speed) SPEED="$2"; shift 2 ;;
    --work) WORK="$2"; shift 2 ;;
    --require-parity) PARITY=(--require-parity); shift ;;
    --features) FEATURES="$2"; shift 2 ;;
    --predictions) PRED="$2"; shift 2 ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "curbside-sim: unknown argument $1 (see --help)" >&2; exit 2 ;;
  esac
done
[[ -n "$DATA" ]] || { echo "curbside-sim: --data TREE is required (see --help)" >&2; exit 2; }
if ((BARE)) && [[ -z "$PERCEPTION_MODEL" ]]; then
  echo "curbside-sim: --perception-only needs a --perception-model" >&2; exit 2
fi
REPLAY_INPUTS=() EXTRACT_INPUTS=() OFFLINE_MODEL="$MODEL" SERVICE_MODELS=(--model "$MODEL")
[[ -z "$PERCEPTION_MODEL" ]] || SERVICE_MODELS+=(--perception-model "$PERCEPTION_MODEL")
if ((BARE)); then
  REPLAY_INPUTS=(--perception-only) EXTRACT_INPUTS=(--perception-only) OFFLINE_MODEL="$PERCEPTION_MODEL"
fi
for tool in curbsided curbside-replay curbside-planner curbside-data curbside-infer curbside-eval-live; do
  [[ -x "$BIN/$tool" ]] || { echo "curbside-sim: $BIN/$tool is not built" >&2; exit 1; }
done
KEEP=1
if [[ -z "$WORK" ]]; then WORK="$(mktemp -d "${TMPDIR:-/tmp}/curbside-sim.XXXXXX")"; KEEP=0; fi
mkdir -p "$WORK"

say() { printf '[sim] %s\n' "$*" >&2; }
PIDS=()
cleanup() {
  local pid
  for pid in "${PIDS[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${PIDS[@]}"; do
    for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "$pid" 2>/dev/null || true
  done
  [[ $KEEP -eq 1 ]] || rm -rf "$WORK"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
wait_for() {  # wait_for FILE TEXT SECONDS
  local i
  for i in $(seq $(( $3 * 10 ))); do grep -q "$2" "$1" 2>/dev/null && return 0; sleep 0.1; done
  return 1
}
step() {  # step LOG command...: runs it, or prints its log and fails
  local log="$1"; shift
  "$@" >"$log" 2>&1 || { cat "$log" >&2; exit 1; }
}

if [[ -z "$FEATURES" || -z "$PRED" ]]; then
  say "offline: the windows' features (the bundle's extractor state) and curbside-infer's answers"
  FEATURES="$WORK/features" PRED="$WORK/infer.csv"
  step "$WORK/extract.log" "$BIN/curbside-data" extract "$DATA" --out "$FEATURES" --state "$MODEL" \
    ${EXTRACT_INPUTS[@]+"${EXTRACT_INPUTS[@]}"}
  step "$WORK/infer.log" "$BIN/curbside-infer" --model "$OFFLINE_MODEL" --input "$FEATURES" --output "$PRED"
fi

say "curbsided ($WORKERS workers) on domain $CURBSIDE_DDS_DOMAIN, loopback only"
"$BIN/curbsided" "${SERVICE_MODELS[@]}" --workers "$WORKERS" --instance-id curbside-sim >"$WORK/curbsided.log" 2>&1 &
SVC=$!
PIDS+=($SVC)
wait_for "$WORK/curbsided.log" "curbsided: READY" 60 || { cat "$WORK/curbsided.log" >&2; exit 1; }
"$BIN/curbside-planner" --model "$MODEL" --format json >"$WORK/planner.jsonl" 2>"$WORK/planner.err" &
PLANNER=$!
PIDS+=($PLANNER)
wait_for "$WORK/planner.err" "service matched" 30 || { cat "$WORK/planner.err" >&2; exit 1; }

say "replay: the $SPLIT split as $VEHICLES vehicles at ${SPEED}x its 30 fps (load average: $(cut -d' ' -f1-3 /proc/loadavg))"
rc=0
"$BIN/curbside-replay" --observations --data "$DATA" --split "$SPLIT" --vehicles "$VEHICLES" --speed "$SPEED" \
  --quiet --manifest "$WORK/manifest.csv" ${REPLAY_INPUTS[@]+"${REPLAY_INPUTS[@]}"} >"$WORK/replay.log" 2>&1 || rc=$?
sleep 1.5   # the last answers arrive
kill -TERM "$PLANNER" 2>/dev/null || true
wait "$PLANNER" || rc=$?
kill -TERM "$SVC" 2>/dev/null || true
wait "$SVC" || rc=$?
say "load average after the replay: $(cut -d' ' -f1-3 /proc/loadavg)"
cat "$WORK/replay.log" >&2
grep 'planner summary' "$WORK/planner.err" >&2 || true
[[ $rc -eq 0 ]] || { say "a live process failed (exit $rc); logs in $WORK"; KEEP=1; exit 1; }

"$BIN/curbside-eval-live" --features "$FEATURES" --predictions "$PRED" --model "$MODEL" \
  --split "$SPLIT" --planner-log "$WORK/planner.jsonl" --manifest "$WORK/manifest.csv" \
  --json "$WORK/live.json" "${PARITY[@]}"
