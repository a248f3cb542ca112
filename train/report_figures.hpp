// The PNG figures of the training report (OpenCV drawing, 640 × 520 or 520 × 520): reliability
// diagram, risk–coverage curve, ROC and a 4×4 attention heatmap, each from one seed's per-sample
// test outputs. write_report draws them for the best seed.
//   bool ok = plot_roc(best.test.p_cal, test.label, test.bayes_posterior, dir / "roc.png");
// Thread safety: pure functions over values; each writes only its file.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace curbside::train {

// Class-1 reliability (15 bins) of p_raw and of p_cal, with the ECE of each and tau in the legend.
bool plot_reliability(const std::vector<double>& p_raw, const std::vector<double>& p_cal, double tau,
                      const std::vector<int>& label, const std::filesystem::path& file);

// Selective risk against coverage when samples are ranked by d2_cc; correct[i] is 1 where the
// prediction at the threshold is right.
bool plot_risk_coverage(const std::vector<double>& d2_cc, const std::vector<int>& correct,
                        const std::filesystem::path& file);

// ROC of p_cal, and of the Bayes posterior when `bayes` is not empty (synthetic data).
bool plot_roc(const std::vector<double>& p_cal, const std::vector<int>& label, const std::vector<float>& bayes,
              const std::filesystem::path& file);

// One sample's head-averaged 4×4 cross-stream attention `a` (row-major, rows query tokens).
bool plot_attention(const float* a, const std::string& title, const std::filesystem::path& file);

}  // namespace curbside::train
