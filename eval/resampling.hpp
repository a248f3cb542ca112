// Group jackknife: how much a statistic moves when one group (e.g. a video, whose windows are
// strongly correlated) is left out, and the standard error that follows from it. A per-sample
// standard error would treat the 16-frame windows of one track as independent evidence.
//   auto loo = curbside::eval::auc_leave_one_group_out(scores, labels, video_ids);
//   double se = curbside::eval::jackknife_se(loo);
// Thread safety: pure functions; safe to call concurrently.
#pragma once

#include <vector>

namespace curbside::eval {

// Number of groups in dense 0-based ids: max + 1 (0 for no samples).
int group_count(const std::vector<int>& group);

// Element g: auc_roc over the samples whose group is not g, for g in 0..group_count-1.
// group holds dense 0-based ids; sizes must match. NaN where the rest lacks a class.
std::vector<double> auc_leave_one_group_out(const std::vector<double>& score, const std::vector<int>& label,
                                            const std::vector<int>& group);

// Jackknife standard error from G leave-one-out values t_g:
// sqrt((G - 1) / G * sum_g (t_g - mean t)^2). For the sample mean it equals s / sqrt(G).
// NaN for fewer than 2 values or any NaN value.
double jackknife_se(const std::vector<double>& leave_one_out);

}  // namespace curbside::eval
