// curbside-eval-psi: the official PSI competition scores (FORMAT.md §9) of a prediction file.
//   curbside-eval-psi --gt val_intent_gt.json --pred val_intent_pred.json
//   curbside-eval-psi --task driving --gt val_driving_gt.json --pred val_driving_pred.json
// Exit codes: 0 scored, 1 unreadable/corrupt/incomplete file, 2 bad command line.
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "curbside/data/prediction_json.hpp"
#include "curbside/data/psi_eval.hpp"

namespace {

int usage_error(const std::string& message) {
  std::cerr << "curbside-eval-psi: " << message << " (see --help)\n";
  return 2;
}

// An empty path counts as a missing one (it would name the current or the root directory).
std::string non_empty(const std::string& value) { return value.empty() ? "must not be empty" : ""; }

int fail(const curbside::Status& s) {
  std::cerr << "curbside-eval-psi: " << s.to_string() << "\n";
  return 1;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace curbside::data;
  CLI::App app{
      "curbside-eval-psi: scores a PSI competition prediction file exactly as the official\n"
      "evaluate_results.py.",
      "curbside-eval-psi"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.footer(
      "intent: Acc, macro F1 (the ranking score), mAcc and the confusion matrix, over the GT keys; a\n"
      "        missing prediction is an error.\n"
      "driving: speed/direction Acc and mAcc and their mean, over the prediction keys.\n"
      "Exit codes: 0 scored, 1 unreadable/corrupt/incomplete file, 2 bad command line.");
  std::string gt_path, pred_path, task = "intent";
  app.add_option("--gt", gt_path, "ground-truth file in the official format")
      ->type_name("GT.json")
      ->required()
      ->check(non_empty);
  app.add_option("--pred", pred_path, "prediction file in the official format")
      ->type_name("PRED.json")
      ->required()
      ->check(non_empty);
  app.add_option("--task", task, "what the files hold: intent (default) or driving")
      ->check(CLI::IsMember({"intent", "driving"}));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }

  if (task == "intent") {
    auto gt = read_intent_json(gt_path);
    if (!gt) return fail(gt.status());
    auto pred = read_intent_json(pred_path);
    if (!pred) return fail(pred.status());
    auto score = evaluate_intent(*gt, *pred, pred_path);
    if (!score) return fail(score.status());
    std::cout << format_intent_score(*score);
  } else {
    auto gt = read_driving_json(gt_path);
    if (!gt) return fail(gt.status());
    auto pred = read_driving_json(pred_path);
    if (!pred) return fail(pred.status());
    auto score = evaluate_driving(*gt, *pred, gt_path);
    if (!score) return fail(score.status());
    std::cout << format_driving_score(*score);
  }
  return 0;
}
