#!/usr/bin/env bash
# planning_live_scoring_test (integration): scripts/curbside-sim.sh end to end on a tiny
# synthetic tree — curbsided with model/default, the planner and 2 replaying vehicles over
# loopback (the environment CTest sets: the loopback profile and a domain of its own) — then:
# every window of a replayed frame has one outcome, at least 90 % reach the service and are
# answered (planning/cli/live_scoring_checks.py: a DEGRADED status's fallbacks count only when a
# frame was lost, shed or expired), the comparison
# with the offline answers is made and reported, and windows whose answers are taken out of the
# log are counted as no_answer, not dropped; and every answered window's p_cal is the offline
# pipeline's within 1e-5 (--require-parity, so its action and rule are the offline ones too),
# but for windows with an observed frame that has no decision line (the service may never have
# had it: a loaded machine can overflow its history), which must stay under 10 %.
# Then the same vehicles without descriptions and driving decisions (--perception-only): every
# answered window's p_cal is model/perception-only's offline answer on perception-only windows,
# which only that bundle answering them live can give.
#   bash planning/cli/live_scoring_test.sh BUILD_DIR
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
BUILD="$1"
WORK="$BUILD/test-tmp/live_scoring.$$"
rm -rf "$WORK"
mkdir -p "$WORK"
trap 'rm -rf "$WORK"' EXIT
: "${CURBSIDE_DDS_DOMAIN:?set by CTest}"
[[ "${CURBSIDE_REQUIRE_LOOPBACK:-}" == 1 ]] || { echo "live_scoring_test: run through ctest (loopback)" >&2; exit 1; }

"$BUILD/bin/curbside-synth" --preset tiny --seed 7 --out "$WORK/tree" >"$WORK/synth.log" 2>&1 || { cat "$WORK/synth.log"; exit 1; }
CURBSIDE_BUILD_DIR="$BUILD" "$ROOT/scripts/curbside-sim.sh" --data "$WORK/tree" --vehicles 2 --speed 2 \
  --model "$ROOT/model/default" --work "$WORK/sim" --require-parity | tee "$WORK/sim.out"

# The same log without vehicle 1's answers: its windows become no_answer, none disappears.
grep -Ev '"vehicle":1[,}]' "$WORK/sim/planner.jsonl" >"$WORK/cut.jsonl"
"$BUILD/bin/curbside-eval-live" --features "$WORK/sim/features" --predictions "$WORK/sim/infer.csv" \
  --model "$ROOT/model/default" --planner-log "$WORK/cut.jsonl" --manifest "$WORK/sim/manifest.csv" \
  --json "$WORK/cut.json" >/dev/null

python3 - "$WORK/sim/live.json" "$WORK/cut.json" "$ROOT/planning/cli" <<'PY'
import json, sys
full, cut = (json.load(open(p)) for p in sys.argv[1:3])
def check(ok, what):
    if not ok:
        sys.exit("live_scoring_test: " + what)
sys.path.insert(0, sys.argv[3])
from live_scoring_checks import check_reached
for r in (full, cut):
    check(sum(r["outcomes"].values()) == r["windows"], "outcomes do not add up to the split's windows")
    check(r["windows"] - r["outcomes"]["not_sent"] == r["windows_replayed"], "a replayed window has no outcome")
    check(r["p_cal_differs"] <= r["windows_answered"] and r["action_differs"] <= r["p_cal_differs"] + r["windows_answered"],
          "the comparison with offline is missing")
check(full["windows_replayed"] == full["windows"], "the replay did not cover the whole test split")
check_reached(full, "annotated vehicles")
check(full["p_cal_differs"] == 0 and full["action_differs"] == 0,
      "answered windows differ from offline: %d in p_cal, %d in action or rule" % (full["p_cal_differs"], full["action_differs"]))
check(cut["windows_replayed"] == full["windows_replayed"], "cutting answers dropped windows")
check(cut["windows_answered"] < full["windows_answered"], "vehicle 1's answers were not cut")
gained = cut["outcomes"]["no_answer"] - full["outcomes"]["no_answer"]
lost = sum(full["outcomes"][k] - cut["outcomes"][k] for k in full["outcomes"] if k not in ("no_answer", "not_sent"))
check(gained > 0 and gained == lost, "the cut answers are not all counted as no_answer")
print("live_scoring_test: annotated vehicles: %d windows, %d answered live (%d with p_cal beyond 1e-5 of offline, %d with another "
      "action or rule); %d counted as no_answer once vehicle 1's lines are cut"
      % (full["windows_replayed"], full["windows_answered"], full["p_cal_differs"], full["action_differs"],
         cut["outcomes"]["no_answer"]))
PY

CURBSIDE_BUILD_DIR="$BUILD" "$ROOT/scripts/curbside-sim.sh" --data "$WORK/tree" --vehicles 2 --speed 2 \
  --model "$ROOT/model/default" --perception-only --work "$WORK/bare" --require-parity | tee "$WORK/bare.out"
python3 - "$WORK/bare/live.json" "$ROOT/planning/cli" <<'PY'
import json, sys
sys.path.insert(0, sys.argv[2])
from live_scoring_checks import check_reached
r = json.load(open(sys.argv[1]))
if r["windows_replayed"] != r["windows"]:
    sys.exit("live_scoring_test: perception-only vehicles: the replay did not cover the whole test split")
check_reached(r, "perception-only vehicles")
print("live_scoring_test: perception-only vehicles: %d windows, %d answered live, %d compared, all by "
      "model/perception-only (p_cal within 1e-5 of its offline answers)"
      % (r["windows_replayed"], r["windows_answered"], r["windows_compared"]))
PY
