#include "curbside/data/psi_eval.hpp"

#include <algorithm>
#include <cfenv>
#include <cmath>
#include <cstdio>
#include <limits>

namespace curbside::data {

double round_half_even(double x) noexcept {
  // nearbyint honours the current rounding mode; the default (and the only one we use) is
  // FE_TONEAREST, i.e. ties to even, which is what numpy.round does.
  const double r = std::nearbyint(x);
  if (std::fegetround() == FE_TONEAREST) return r;
  const double f = std::floor(x);
  const double d = x - f;
  if (d < 0.5) return f;
  if (d > 0.5) return f + 1;
  return std::fmod(f, 2.0) == 0 ? f : f + 1;
}

Confusion Confusion::build(const std::vector<int>& gt, const std::vector<int>& pred) {
  Confusion c;
  c.labels = gt;
  c.labels.insert(c.labels.end(), pred.begin(), pred.end());
  std::sort(c.labels.begin(), c.labels.end());
  c.labels.erase(std::unique(c.labels.begin(), c.labels.end()), c.labels.end());
  const size_t k = c.labels.size();
  c.counts.assign(k, std::vector<int64_t>(k, 0));
  auto index = [&](int label) {
    return static_cast<size_t>(std::lower_bound(c.labels.begin(), c.labels.end(), label) - c.labels.begin());
  };
  for (size_t i = 0; i < gt.size() && i < pred.size(); ++i) ++c.counts[index(gt[i])][index(pred[i])];
  c.n = static_cast<int64_t>(std::min(gt.size(), pred.size()));
  return c;
}

double Confusion::accuracy() const noexcept {
  if (n == 0) return std::numeric_limits<double>::quiet_NaN();
  int64_t diag = 0;
  for (size_t i = 0; i < labels.size(); ++i) diag += counts[i][i];
  return static_cast<double>(diag) / static_cast<double>(n);
}

double Confusion::macro_f1() const noexcept {
  if (labels.empty()) return std::numeric_limits<double>::quiet_NaN();
  const size_t k = labels.size();
  double sum = 0;
  for (size_t c = 0; c < k; ++c) {
    int64_t tp = counts[c][c], fp = 0, fn = 0;
    for (size_t o = 0; o < k; ++o) {
      if (o == c) continue;
      fp += counts[o][c];
      fn += counts[c][o];
    }
    const int64_t denom = 2 * tp + fp + fn;
    sum += denom == 0 ? 0.0 : 2.0 * static_cast<double>(tp) / static_cast<double>(denom);
  }
  return sum / static_cast<double>(k);
}

double Confusion::mean_class_accuracy(bool min_row_one) const noexcept {
  if (labels.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = 0;
  for (size_t r = 0; r < labels.size(); ++r) {
    int64_t row = 0;
    for (int64_t v : counts[r]) row += v;
    if (min_row_one) row = std::max<int64_t>(row, 1);
    sum += row == 0 ? std::numeric_limits<double>::quiet_NaN()
                    : static_cast<double>(counts[r][r]) / static_cast<double>(row);
  }
  return sum / static_cast<double>(labels.size());
}

Result<IntentScore> evaluate_intent(const IntentTable& gt, const IntentTable& pred, const std::string& pred_name) {
  std::vector<int> y_true, y_pred;
  for (const auto& [video, tracks] : gt) {
    const auto pv = pred.find(video);
    for (const auto& [track, frames] : tracks) {
      for (const auto& [frame, record] : frames) {
        const std::string key = video + "." + track + "." + frame;
        if (record.intent != std::floor(record.intent) || std::fabs(record.intent) > 1e9) {
          return invalid_argument("ground truth: " + key + ".intent: expected an integer class");
        }
        const IntentRecord* p = nullptr;
        if (pv != pred.end()) {
          const auto pt = pv->second.find(track);
          if (pt != pv->second.end()) {
            const auto pf = pt->second.find(frame);
            if (pf != pt->second.end()) p = &pf->second;
          }
        }
        if (p == nullptr) return not_found(pred_name + ": " + key + ": missing prediction");
        const double r = round_half_even(p->intent);
        if (std::fabs(r) > 1e9) return invalid_argument(pred_name + ": " + key + ".intent: out of range");
        y_true.push_back(static_cast<int>(record.intent));
        y_pred.push_back(static_cast<int>(r));
      }
    }
  }
  if (y_true.empty()) return invalid_argument("ground truth: no samples");
  IntentScore s;
  s.confusion = Confusion::build(y_true, y_pred);
  s.accuracy = s.confusion.accuracy();
  s.macro_f1 = s.confusion.macro_f1();
  s.mean_class_accuracy = s.confusion.mean_class_accuracy(false);
  return s;
}

Result<DrivingScore> evaluate_driving(const DrivingTable& gt, const DrivingTable& pred, const std::string& gt_name) {
  std::vector<int> gs, ps, gd, pd;
  for (const auto& [video, frames] : pred) {
    const auto gv = gt.find(video);
    for (const auto& [frame, record] : frames) {
      const DrivingRecord* g = nullptr;
      if (gv != gt.end()) {
        const auto gf = gv->second.find(frame);
        if (gf != gv->second.end()) g = &gf->second;
      }
      if (g == nullptr) return not_found(gt_name + ": " + video + "." + frame + ": not in the ground truth");
      gs.push_back(g->speed);
      ps.push_back(record.speed);
      gd.push_back(g->direction);
      pd.push_back(record.direction);
    }
  }
  if (gs.empty()) return invalid_argument("prediction: no samples");
  DrivingScore s;
  s.speed = Confusion::build(gs, ps);
  s.direction = Confusion::build(gd, pd);
  s.speed_accuracy = s.speed.accuracy();
  s.direction_accuracy = s.direction.accuracy();
  s.speed_mean_class_accuracy = s.speed.mean_class_accuracy(true);
  s.direction_mean_class_accuracy = s.direction.mean_class_accuracy(true);
  s.score = 0.5 * (s.speed_mean_class_accuracy + s.direction_mean_class_accuracy);
  return s;
}

namespace {
std::string fixed6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}
std::string label_list(const Confusion& c) {
  std::string out;
  for (size_t i = 0; i < c.labels.size(); ++i) out += (i ? "," : "") + std::to_string(c.labels[i]);
  return out;
}
}  // namespace

std::string format_confusion(const Confusion& c) {
  std::string out = "[";
  for (size_t r = 0; r < c.counts.size(); ++r) {
    out += r ? ",[" : "[";
    for (size_t k = 0; k < c.counts[r].size(); ++k) out += (k ? "," : "") + std::to_string(c.counts[r][k]);
    out += "]";
  }
  return out + "]";
}

std::string format_intent_score(const IntentScore& s) {
  return "samples " + std::to_string(s.confusion.n) + "\n" + "Acc " + fixed6(s.accuracy) + "\n" + "macro_F1 " +
         fixed6(s.macro_f1) + "\n" + "mAcc " + fixed6(s.mean_class_accuracy) + "\n" + "confusion " +
         format_confusion(s.confusion) + " (rows = GT " + label_list(s.confusion) + "; columns = predicted)\n";
}

std::string format_driving_score(const DrivingScore& s) {
  return "samples " + std::to_string(s.speed.n) + "\n" + "speed_Acc " + fixed6(s.speed_accuracy) + "\n" +
         "speed_mAcc " + fixed6(s.speed_mean_class_accuracy) + "\n" + "direction_Acc " + fixed6(s.direction_accuracy) +
         "\n" + "direction_mAcc " + fixed6(s.direction_mean_class_accuracy) + "\n" + "score " + fixed6(s.score) + "\n" +
         "speed_confusion " + format_confusion(s.speed) + " (labels " + label_list(s.speed) + ")\n" +
         "direction_confusion " + format_confusion(s.direction) + " (labels " + label_list(s.direction) + ")\n";
}

}  // namespace curbside::data
