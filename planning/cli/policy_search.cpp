#include "curbside/planning/cli/policy_search.hpp"

#include <cmath>
#include <limits>
#include <tuple>

#include "curbside/planning/operating_point.hpp"

namespace curbside::planning {
namespace {

constexpr float kOff = std::numeric_limits<float>::infinity();

// The grid of the CAUTION rules (off first: a rule is on only if it buys something).
std::vector<float> caution_p_cal_grid(float cross) {
  std::vector<float> g{kOff};
  for (int k = 1; k <= 19; ++k) {
    const float c = 0.05f * static_cast<float>(k);
    if (c < cross) g.push_back(c);
  }
  return g;
}
const float kKlGrid[] = {kOff, 0.9f, 0.95f, 0.99f};
const float kD2Grid[] = {kOff, 0.5f, 0.6f, 0.7f, 0.8f, 0.9f};

int rules_on(const client::PolicyThresholds& th) {
  return static_cast<int>(std::isfinite(th.caution_p_cal)) + static_cast<int>(std::isfinite(th.caution_kl_percentile)) +
         static_cast<int>(std::isfinite(th.caution_d2_class_percentile));
}

struct Scored {
  client::PolicyThresholds th;
  PlanningMeasures m;
  bool reached = false, budget = false;
};

// Larger is better: feasible; then recall (or, when the target is out of reach, the lowest
// false-yield rate: as close to it as the policy gets); then the budget, CAUTION on label 1,
// fewer rules, fewer false cautions.
auto key(const Scored& s) {
  const auto nan0 = [](double v) { return std::isnan(v) ? 0.0 : v; };
  return std::make_tuple(s.reached && s.budget, s.reached, s.reached ? 0.0 : -nan0(s.m.false_yield), nan0(s.m.recall),
                         s.budget, nan0(s.m.caution_label1), -rules_on(s.th), -nan0(s.m.false_caution));
}

Result<Scored> score(const PedestrianTimelines& val, const InferAnswers& answers, const client::PolicyThresholds& th,
                     bool reached, const PolicyObjective& obj, int n_rules) {
  auto t = TallyTable::tally(val, policy_decisions(answers, th, std::nullopt), n_rules);
  if (!t) return t.status();
  Scored s;
  s.th = th;
  s.m = measures(t->sum(kAllCells), obj.fps);
  s.reached = reached;
  s.budget = s.m.false_caution <= obj.false_caution_budget;
  return s;
}

}  // namespace

Result<FittedPolicy> fit_policy(const PedestrianTimelines& val, const InferAnswers& answers, const PolicyObjective& obj,
                                int n_rules) {
  if (answers.size() != val.size()) {
    return invalid_argument("answers: " + std::to_string(answers.size()) + " for " + std::to_string(val.size()) +
                            " validation windows");
  }
  std::vector<double> p_cal;
  for (const InferAnswer& a : answers) {
    if (a.ok) p_cal.push_back(a.p_cal);
  }
  if (p_cal.empty()) return invalid_argument("answers: no validation row was answered ok");
  const std::vector<double> candidates = candidate_thresholds(p_cal);
  FittedPolicy out;
  bool have = false;
  Scored best;
  for (client::AmbiguousAction amb :
       {client::AmbiguousAction::yield, client::AmbiguousAction::caution, client::AmbiguousAction::rules}) {
    client::PolicyThresholds base;
    base.ambiguous = amb;
    base.caution_p_cal = base.caution_kl_percentile = base.caution_d2_class_percentile = kOff;
    // CAUTION rules never change a YIELD, so the CROSS threshold is matched with them off.
    const DecisionsAt at = [&answers, base](double t) { return policy_decisions(answers, base, t); };
    auto m = match_false_yield(val, at, candidates, obj.target_false_yield, kAllCells, n_rules);
    if (!m) return m.status();
    base.cross_p_cal = std::isfinite(m->threshold) ? static_cast<float>(m->threshold) : 1.0f;
    for (float c : caution_p_cal_grid(base.cross_p_cal)) {
      for (float kl : kKlGrid) {
        for (float d2 : kD2Grid) {
          client::PolicyThresholds th = base;
          th.caution_p_cal = c;
          th.caution_kl_percentile = kl;
          th.caution_d2_class_percentile = d2;
          auto s = score(val, answers, th, m->reached, obj, n_rules);
          if (!s) return s.status();
          ++out.evaluated;
          if (!have || key(*s) > key(best)) best = *s;
          have = true;
        }
      }
    }
  }
  out.thresholds = best.th;
  out.validation = best.m;
  out.target_reached = best.reached;
  out.budget_met = best.budget;
  return out;
}

std::vector<PolicyVariant> policy_variants(const client::PolicyThresholds& fitted) {
  const client::PolicyThresholds builtin;
  std::vector<PolicyVariant> v;
  v.push_back({"without the out-of-distribution rule", "abstained", fitted, OodRule::falls_through});
  for (client::AmbiguousAction amb :
       {client::AmbiguousAction::yield, client::AmbiguousAction::caution, client::AmbiguousAction::rules}) {
    if (amb == fitted.ambiguous) continue;
    PolicyVariant x{std::string("ambiguous: ") + client::to_string(amb), "ambiguous", fitted, OodRule::yield};
    x.thresholds.ambiguous = amb;
    v.push_back(x);
  }
  {
    // With ambiguous rows decided by the rules, the service's decision never makes them CROSS.
    PolicyVariant x{fitted.ambiguous == client::AmbiguousAction::rules
                        ? "CROSS at the service's decision (ambiguous rows: not crossing)"
                        : "CROSS at the service's decision",
                    "crossing", fitted, OodRule::yield};
    x.thresholds.cross_p_cal = std::numeric_limits<float>::quiet_NaN();
    v.push_back(x);
  }
  const auto toggle = [&](const char* rule, float client::PolicyThresholds::*field) {
    PolicyVariant x{"", rule, fitted, OodRule::yield};
    const bool on = std::isfinite(fitted.*field);
    x.thresholds.*field = on ? kOff : builtin.*field;
    x.name = std::string(on ? "without " : "with ") + rule + (on ? "" : " at the built-in value");
    v.push_back(x);
  };
  toggle("uncertain", &client::PolicyThresholds::caution_p_cal);
  toggle("anomalous (KL)", &client::PolicyThresholds::caution_kl_percentile);
  toggle("anomalous (D2)", &client::PolicyThresholds::caution_d2_class_percentile);
  return v;
}

}  // namespace curbside::planning
