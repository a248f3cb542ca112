// Which scored epoch's weights training ends on (TrainOptions::select_every, select_within_se).
// A scored epoch is kept as a candidate only when its validation AUC beats every earlier one
// (a "record"): an epoch that does not improve on an earlier, less-trained one is never
// preferred to it. At the end, the earliest record whose AUC is within k standard errors of
// the best record's is chosen. The standard error is that of the paired AUC difference, by a
// jackknife over validation videos, because windows of one video are not independent.
// k = 0 keeps the best record: the plain best-validation-AUC rule.
//   EpochSelection sel;
//   sel.offer(epoch, auc, [&] { return serialised_weights(); });   // each scored epoch
//   auto pick = sel.choose(1.0, val_label, val_video, [&](const auto& r) { return val_p(r); });
// Plain C++ (weights are opaque bytes). Thread safety: none; use from the training thread only.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace curbside::train {

struct EpochRecord {
  int epoch = 0;
  double val_auc = 0;
  std::string weights;  // serialised module
};

// One record as the choice saw it (reported in the bundle's provenance).
struct SelectionCandidate {
  int epoch = 0;
  double val_auc = 0;
  double gap = 0;     // best record's AUC minus this one's
  double se_gap = 0;  // jackknife standard error of that difference (0 for the best itself)
  bool chosen = false;
  nlohmann::json to_json() const;
  static SelectionCandidate from_json(const nlohmann::json& j);
};

class EpochSelection {
 public:
  // Keeps (epoch, val_auc, save()) if val_auc beats every earlier offer; returns whether it did.
  bool offer(int epoch, double val_auc, const std::function<std::string()>& save);
  const std::vector<EpochRecord>& records() const { return records_; }
  // Restores records saved by a checkpoint (in epoch order).
  void restore(std::vector<EpochRecord> records) { records_ = std::move(records); }
  bool empty() const { return records_.empty(); }

  struct Choice {
    size_t index = 0;  // into records()
    std::vector<SelectionCandidate> candidates;
  };
  // val_p(record) gives that record's validation scores, aligned with label and group (dense
  // video ids); it is called only when k > 0 and there are at least two records. Needs a
  // non-empty selection.
  Choice choose(double k, const std::vector<int>& label, const std::vector<int>& group,
                const std::function<std::vector<double>(const EpochRecord&)>& val_p) const;

 private:
  std::vector<EpochRecord> records_;
};

}  // namespace curbside::train
