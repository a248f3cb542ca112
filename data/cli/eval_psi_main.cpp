// curbside-eval-psi: the official PSI competition scores (FORMAT.md §9) of a prediction file.
//   curbside-eval-psi --gt val_intent_gt.json --pred val_intent_pred.json
//   curbside-eval-psi --task driving --gt val_driving_gt.json --pred val_driving_pred.json
// Exit codes: 0 scored, 1 unreadable/corrupt/incomplete file, 2 bad command line.
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "curbside/data/prediction_json.hpp"
#include "curbside/data/psi_eval.hpp"

namespace {

constexpr const char* kUsage =
    "usage: curbside-eval-psi --gt GT.json --pred PRED.json [--task intent|driving]\n"
    "  Scores a PSI competition prediction file exactly as the official evaluate_results.py:\n"
    "  intent (default): Acc, macro F1 (the ranking score), mAcc and the confusion matrix, over\n"
    "                    the GT keys; a missing prediction is an error.\n"
    "  driving:          speed/direction Acc and mAcc and their mean, over the prediction keys.\n";

int usage_error(const std::string& message) {
  std::cerr << "curbside-eval-psi: " << message << " (see --help)\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace curbside::data;
  std::string gt_path, pred_path, task = "intent";
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string& out) -> bool {
      if (i + 1 >= argc) return false;
      out = argv[++i];
      return true;
    };
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return 0;
    } else if (arg == "--gt") {
      if (!value(gt_path)) return usage_error("--gt needs a file");
    } else if (arg == "--pred") {
      if (!value(pred_path)) return usage_error("--pred needs a file");
    } else if (arg == "--task") {
      if (!value(task)) return usage_error("--task needs intent or driving");
      if (task != "intent" && task != "driving") return usage_error("--task: unknown task '" + task + "'");
    } else {
      return usage_error("unknown argument '" + arg + "'");
    }
  }
  if (gt_path.empty()) return usage_error("missing --gt");
  if (pred_path.empty()) return usage_error("missing --pred");

  if (task == "intent") {
    auto gt = read_intent_json(gt_path);
    if (!gt) return std::cerr << "curbside-eval-psi: " << gt.status().to_string() << "\n", 1;
    auto pred = read_intent_json(pred_path);
    if (!pred) return std::cerr << "curbside-eval-psi: " << pred.status().to_string() << "\n", 1;
    auto score = evaluate_intent(*gt, *pred, pred_path);
    if (!score) return std::cerr << "curbside-eval-psi: " << score.status().to_string() << "\n", 1;
    std::cout << format_intent_score(*score);
  } else {
    auto gt = read_driving_json(gt_path);
    if (!gt) return std::cerr << "curbside-eval-psi: " << gt.status().to_string() << "\n", 1;
    auto pred = read_driving_json(pred_path);
    if (!pred) return std::cerr << "curbside-eval-psi: " << pred.status().to_string() << "\n", 1;
    auto score = evaluate_driving(*gt, *pred, gt_path);
    if (!score) return std::cerr << "curbside-eval-psi: " << score.status().to_string() << "\n", 1;
    std::cout << format_driving_score(*score);
  }
  return 0;
}
