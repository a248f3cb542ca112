#include "curbside/train/epoch_selection.hpp"

#include <cassert>
#include <cmath>

#include "curbside/eval/resampling.hpp"

namespace curbside::train {

nlohmann::json SelectionCandidate::to_json() const {
  return {{"epoch", epoch}, {"val_auc", val_auc}, {"gap", gap}, {"se_gap", se_gap}, {"chosen", chosen}};
}

SelectionCandidate SelectionCandidate::from_json(const nlohmann::json& j) {
  SelectionCandidate c;
  c.epoch = j.at("epoch").get<int>();
  c.val_auc = j.at("val_auc").get<double>();
  c.gap = j.at("gap").get<double>();
  c.se_gap = j.at("se_gap").get<double>();
  c.chosen = j.at("chosen").get<bool>();
  return c;
}

bool EpochSelection::offer(int epoch, double val_auc, const std::function<std::string()>& save) {
  if (!records_.empty() && !(val_auc > records_.back().val_auc)) return false;
  records_.push_back({epoch, val_auc, save()});
  return true;
}

EpochSelection::Choice EpochSelection::choose(
    double k, const std::vector<int>& label, const std::vector<int>& group,
    const std::function<std::vector<double>(const EpochRecord&)>& val_p) const {
  assert(!records_.empty());
  const size_t best = records_.size() - 1;  // records rise, so the last is the best
  Choice c;
  c.index = best;
  c.candidates.resize(records_.size());
  for (size_t i = 0; i < records_.size(); ++i) {
    c.candidates[i].epoch = records_[i].epoch;
    c.candidates[i].val_auc = records_[i].val_auc;
    c.candidates[i].gap = records_[best].val_auc - records_[i].val_auc;
  }
  if (k > 0 && records_.size() > 1) {
    const std::vector<double> loo_best = eval::auc_leave_one_group_out(val_p(records_[best]), label, group);
    for (size_t i = best; i-- > 0;) {  // latest first; the earliest qualifying wins
      std::vector<double> diff = eval::auc_leave_one_group_out(val_p(records_[i]), label, group);
      for (size_t g = 0; g < diff.size(); ++g) diff[g] = loo_best[g] - diff[g];
      const double se = eval::jackknife_se(diff);
      c.candidates[i].se_gap = se;
      if (std::isfinite(se) && c.candidates[i].gap <= k * se) c.index = i;
    }
  }
  c.candidates[c.index].chosen = true;
  return c;
}

}  // namespace curbside::train
