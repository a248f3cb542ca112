#include "curbside/planning/cli/curbside_policy_decisions.hpp"

#include "curbside/model/sample_csv.hpp"

#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <unordered_map>
#include <utility>

namespace curbside::planning {

Result<InferAnswers> read_infer_answers(const std::string& path, const data::FeatureSplit& split) {
  std::ifstream in(path);
  if (!in) return not_found(path + ": cannot open (curbside-infer --output)");
  std::string line;
  if (!std::getline(in, line)) return invalid_argument(path + ": empty file, expected curbside-infer's header");
  const auto header = split_csv_line(line);
  std::map<std::string, size_t> col;
  for (size_t c = 0; c < header.size(); ++c) col[header[c]] = c;
  const char* needed[] = {"id",       "status", "p_cal",         "crossing",
                          "kl_score", "d2_cc",  "kl_percentile", "d2_cc_percentile",
                          "abstain",  "reason"};
  for (const char* name : needed) {
    if (!col.count(name)) return invalid_argument(path + ": header: no column '" + name + "'");
  }
  const std::string prefix = split.name + "/";
  std::unordered_map<std::string, InferAnswer> by_id;
  for (int line_no = 2; std::getline(in, line); ++line_no) {
    const auto c = split_csv_line(line);
    if (c.size() < header.size()) {
      return invalid_argument(path + ": line " + std::to_string(line_no) + ": " + std::to_string(c.size()) +
                              " cells, the header has " + std::to_string(header.size()));
    }
    const std::string& id = c[col["id"]];
    if (id.compare(0, prefix.size(), prefix) != 0) continue;  // another split's row
    InferAnswer a;
    a.ok = c[col["status"]] == "ok";
    if (a.ok) {
      auto num = [&](const char* name, float& out) -> Status {
        const std::string& s = c[col[name]];
        char* end = nullptr;
        out = std::strtof(s.c_str(), &end);
        if (s.empty() || *end != '\0') {
          std::string m = path;
          m += ": line " + std::to_string(line_no);
          m += std::string(": ") + name;
          m += ": '" + s;
          m += "' is not a number";
          return invalid_argument(std::move(m));
        }
        return Status::ok_status();
      };
      CURBSIDE_RETURN_IF_ERROR(num("p_cal", a.p_cal));
      CURBSIDE_RETURN_IF_ERROR(num("kl_score", a.kl_score));
      CURBSIDE_RETURN_IF_ERROR(num("d2_cc", a.d2_cc));
      CURBSIDE_RETURN_IF_ERROR(num("kl_percentile", a.kl_percentile));
      CURBSIDE_RETURN_IF_ERROR(num("d2_cc_percentile", a.d2_cc_percentile));
      a.crossing = c[col["crossing"]] == "1";
      a.abstain = c[col["abstain"]] == "1";
      a.reason = c[col["reason"]];
    }
    by_id[id] = a;
  }
  InferAnswers out;
  out.reserve(split.keys.size());
  for (const auto& k : split.keys) {
    const std::string id = prefix + k.video + "/" + k.track + "/" + std::to_string(k.frame);
    auto it = by_id.find(id);
    if (it == by_id.end()) {
      std::string m = path;
      m += ": no row with id " + id;
      m += " (run curbside-infer on this dataset)";
      return not_found(std::move(m));
    }
    out.push_back(it->second);
  }
  return out;
}

msg::PedestrianIntent to_intent(const InferAnswer& a, std::optional<double> threshold) {
  msg::PedestrianIntent p;
  p.p_cal(a.p_cal);
  p.kl_score(a.kl_score);
  p.d2_class(a.d2_cc);
  p.kl_percentile(a.kl_percentile);
  p.d2_class_percentile(a.d2_cc_percentile);
  const bool crossing = threshold ? a.p_cal >= *threshold : a.crossing;
  p.decision(a.abstain ? msg::DECISION_ABSTAIN : crossing ? msg::DECISION_CROSS : msg::DECISION_NO_CROSS);
  p.reason(a.reason == "ambiguous"             ? msg::REASON_AMBIGUOUS
           : a.reason == "out_of_distribution" ? msg::REASON_OUT_OF_DISTRIBUTION
                                               : msg::REASON_CONFIDENT);
  return p;
}

std::vector<FrameDecision> policy_decisions(const InferAnswers& answers, const client::PolicyThresholds& th,
                                            std::optional<double> threshold, OodRule ood) {
  client::PolicyThresholds t = th;
  if (threshold) t.cross_p_cal = static_cast<float>(*threshold);
  std::vector<FrameDecision> d(answers.size());
  for (size_t i = 0; i < answers.size(); ++i) {
    InferAnswer a = answers[i];
    if (ood == OodRule::falls_through && a.abstain && a.reason == "out_of_distribution") {
      a.abstain = false;  // as if the service had decided it: CROSS by the bundle's threshold or cross_p_cal
      a.reason = "none";
    }
    // A rejected row: the service answers the frame with a status other than OK.
    const client::PedestrianVerdict v =
        a.ok ? client::decide_pedestrian(to_intent(a, std::nullopt), t)
             : client::PedestrianVerdict{client::Action::yield, client::Rule::frame_status};
    d[i] = {static_cast<PlanAction>(static_cast<int>(v.action)), static_cast<int>(v.rule)};
  }
  return d;
}

std::vector<std::string> policy_rule_names() {
  std::vector<std::string> names;
  names.reserve(client::kNumRules);
  for (int r = 0; r < client::kNumRules; ++r) names.emplace_back(client::to_string(static_cast<client::Rule>(r)));
  return names;
}

}  // namespace curbside::planning
