"""The reach checks both runs of live_scoring_test.sh make on a curbside-eval-live JSON report."""
import sys


def fail(what):
    sys.exit("live_scoring_test: " + what)


def check_reached(r, who):
    """At least 90 % of the replayed windows reached the service and were answered.

    A loaded machine may overflow the service's reader history: a frame lost before the service
    (no decision line; at most 1 % of them), after which its status turns DEGRADED for a period
    and the planner answers the windows of that period YIELD for the service's state. Those
    windows reached the service, but such fallbacks are only allowed when a frame really was
    lost, shed or expired.
    """
    o = r["outcomes"]
    reached = r["windows_answered"] + o["service_state"]
    if not reached > 0.9 * r["windows_replayed"]:
        fail("%s: fewer than 90 %% of the windows answered live (%d answered, %d under a service-state "
             "fallback, of %d)" % (who, r["windows_answered"], o["service_state"], r["windows_replayed"]))
    lost = r["frames_replayed"] - r["frames_answered"]
    if lost > 0.01 * r["frames_replayed"]:
        fail("%s: more than 1 %% of the replayed frames have no decision line (%d of %d)"
             % (who, lost, r["frames_replayed"]))
    if o["service_state"] > 0 and lost == 0 and o["shed"] == 0 and o["expired"] == 0:
        fail("%s: %d windows fell back on the service's state, but no frame was lost, shed or expired"
             % (who, o["service_state"]))
    if not r["windows_compared"] > 0.9 * r["windows_answered"]:
        fail("%s: fewer than 90 %% of the answered windows compared with offline (%d of %d)"
             % (who, r["windows_compared"], r["windows_answered"]))
