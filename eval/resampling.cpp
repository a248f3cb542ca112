#include "curbside/eval/resampling.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>

#include "curbside/eval/classification.hpp"

namespace curbside::eval {

int group_count(const std::vector<int>& group) {
  return group.empty() ? 0 : *std::max_element(group.begin(), group.end()) + 1;
}

std::vector<double> auc_leave_one_group_out(const std::vector<double>& score, const std::vector<int>& label,
                                            const std::vector<int>& group) {
  assert(score.size() == label.size() && score.size() == group.size());
  const int n_groups = group_count(group);
  std::vector<double> out(static_cast<size_t>(n_groups));
  std::vector<double> s;
  std::vector<int> y;
  for (int g = 0; g < n_groups; ++g) {
    s.clear();
    y.clear();
    for (size_t i = 0; i < score.size(); ++i) {
      if (group[i] == g) continue;
      s.push_back(score[i]);
      y.push_back(label[i]);
    }
    out[static_cast<size_t>(g)] = auc_roc(s, y);
  }
  return out;
}

double jackknife_se(const std::vector<double>& leave_one_out) {
  const size_t g = leave_one_out.size();
  if (g < 2) return std::numeric_limits<double>::quiet_NaN();
  double mean = 0;
  for (double t : leave_one_out) mean += t;
  mean /= static_cast<double>(g);
  double ss = 0;
  for (double t : leave_one_out) ss += (t - mean) * (t - mean);  // NaN propagates
  return std::sqrt(static_cast<double>(g - 1) / static_cast<double>(g) * ss);
}

}  // namespace curbside::eval
