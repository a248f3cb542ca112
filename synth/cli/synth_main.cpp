// curbside-synth: writes a synthetic PSI 2.0-style tree with known ground truth (docs/data.md).
//   curbside-synth --out ROOT [--preset tiny|psi2] [--videos N] [--seed S]
//   curbside-synth --ablation | --reference [--preset ...] [--videos N] [--seed S]   (print, write nothing)
// Exit codes: 0 done, 1 the tree could not be sampled or written, 2 bad command line.
#include <cstdio>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "curbside/eval/calibration.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/synth/synth_tree.hpp"
#include "curbside/synth/window_posterior.hpp"

#ifndef CURBSIDE_SHARED_DIR
#define CURBSIDE_SHARED_DIR ""
#endif

namespace {

namespace synth = curbside::data::synth;

int usage_error(const std::string& message) {
  std::fprintf(stderr, "curbside-synth: %s (see --help)\n", message.c_str());
  return 2;
}

int fail(const curbside::Status& s) {
  std::fprintf(stderr, "curbside-synth: %s\n", s.to_string().c_str());
  return 1;
}

// --seed: CLI11 would read "-1" into the unsigned seed as 2^64 - 1.
std::string non_negative(const std::string& value) {
  return !value.empty() && value[0] != '-' ? "" : "expected a non-negative integer, got '" + value + "'";
}

// What the test split's targets ask: the posterior under each video's own family, and under
// the normal family for every video, on the whole split and on each family.
int print_reference(const synth::SynthConfig& cfg) {
  std::vector<synth::PlannedVideo> plan;
  auto videos = synth::sample_videos(cfg, &plan);
  if (!videos) return fail(videos.status());
  std::printf("%-36s %-12s %7s %8s %7s %10s %7s\n", "test posterior", "windows", "n", "rate", "mean p", "AUC", "ECE1");
  for (synth::PosteriorFamily family : {synth::PosteriorFamily::own, synth::PosteriorFamily::normal}) {
    const synth::WindowScores s = synth::bayes_scores(*videos, plan, "test", {}, family);
    for (int group = -1; group < 2; ++group) {
      std::vector<double> p;
      std::vector<int> y;
      for (size_t i = 0; i < s.label.size(); ++i) {
        if (group >= 0 && s.shifted[i] != group) continue;
        p.push_back(s.p_label[i]);
        y.push_back(s.label[i]);
      }
      if (y.empty()) continue;
      double rate = 0, mean_p = 0;
      for (size_t i = 0; i < y.size(); ++i) {
        rate += y[i];
        mean_p += p[i];
      }
      std::printf(
          "%-36s %-12s %7zu %8.3f %7.3f %10.4f %7.4f\n",
          family == synth::PosteriorFamily::own ? "own family (the sidecar's)" : "normal family for every video",
          group < 0 ? "all" : (group ? "shifted" : "non-shifted"), y.size(), rate / static_cast<double>(y.size()),
          mean_p / static_cast<double>(y.size()), curbside::eval::auc_roc(p, y), curbside::eval::ece_class1(p, y));
    }
  }
  return 0;
}

// Bayes AUC on val with one evidence source withheld at a time (no tree is written).
int print_ablation(const synth::SynthConfig& cfg) {
  std::vector<synth::PlannedVideo> plan;
  auto videos = synth::sample_videos(cfg, &plan);
  if (!videos) return fail(videos.status());
  using synth::EvidenceMask;
  // {scene_prior, kinematics, speed, decisions, text}: which evidence the posterior may use.
  const struct {
    const char* name;
    EvidenceMask mask;
  } rows[] = {{"all", {}},
              {"-scene_prior", {false, true, true, true, true}},
              {"-kinematics", {true, false, true, true, true}},
              {"-speed", {true, true, false, true, true}},
              {"-decisions", {true, true, true, false, true}},
              {"-text", {true, true, true, true, false}},
              {"text only", {false, false, false, false, true}},
              {"kinematics only", {false, true, false, false, false}},
              {"speed only", {false, false, true, false, false}},
              {"decisions only", {false, false, false, true, false}},
              {"scene_prior only", {true, false, false, false, false}}};
  using synth::TargetRole;
  std::printf("val bayes_auc    %-16s %8s %13s %11s\n", "evidence", "all", "ego-relevant", "bystanders");
  for (const auto& r : rows) {
    // One posterior pass per row; the roles are subsets of its windows.
    const auto s = synth::bayes_scores(*videos, plan, "val", r.mask);
    std::printf("val bayes_auc    %-16s %8.4f %13.4f %11.4f\n", r.name, s.auc(TargetRole::any),
                s.auc(TargetRole::ego_relevant), s.auc(TargetRole::bystander));
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "curbside-synth: writes ROOT/PSI2.0_TrainVal/{annotations/...,splits/PSI2_split.json} in the\n"
      "PSI 2.0 layout (key-frame cognitive annotations) and ROOT/synthetic_truth.json (Bayes\n"
      "posterior per sample).",
      "curbside-synth"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.footer(
      "--ablation: over all targets and per role (ego-relevant, bystanders), each source withheld and\n"
      "            each alone.\n"
      "--reference: the normal-family posterior takes every video for the normal family: what a model\n"
      "             that learned the normal scenes perfectly would score.\n"
      "Exit codes: 0 done, 1 the tree could not be sampled or written, 2 bad command line.");
  synth::SynthConfig cfg;
  cfg.shared_dir = CURBSIDE_SHARED_DIR;
  std::string out;
  bool ablation = false, reference = false;
  app.add_option("--out", out, "root of the tree to write (required unless --ablation or --reference)")
      ->type_name("ROOT");
  app.add_option("--preset", cfg.preset,
                 "tiny: 16 videos, 8/4/4 (default); psi2: the 193 official names of PSI2_split.json, 108/35/50")
      ->check(CLI::IsMember({"tiny", "psi2"}));
  app.add_option("--videos", cfg.n_videos, "N videos video_0001..N in the official split proportions")
      ->type_name("N")
      ->check(CLI::Range(3, 9999));
  app.add_option("--seed", cfg.seed, "random seed (default 1); the same seed gives byte-identical trees")
      ->type_name("S")
      ->check(non_negative);
  app.add_flag("--ablation", ablation, "print val Bayes AUC with each evidence source withheld; writes nothing");
  app.add_flag("--reference", reference,
               "print test AUC and class-1 ECE of the posterior and of the normal-family one; writes nothing");
  app.add_option("--shared", cfg.shared_dir,
                 "directory holding psi/data/PSI2_split.json (default: the build's CURBSIDE_SHARED_DIR)")
      ->type_name("DIR");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }
  if (reference) return print_reference(cfg);
  if (ablation) return print_ablation(cfg);
  if (out.empty()) return usage_error("--out is required");
  auto summary = synth::write_synthetic_tree(cfg, out);
  if (!summary) return fail(summary.status());
  std::printf("wrote %s in %.2f s\n", out.c_str(), summary->seconds);
  std::printf("%-6s %7s %9s %8s %9s %8s %9s\n", "split", "videos", "segments", "samples", "positive", "shifted",
              "bayes_auc");
  for (size_t s = 0; s < summary->splits.size(); ++s) {
    const auto& x = summary->splits[s];
    std::printf("%-6s %7d %9d %8d %8.1f%% %8d %9.4f\n", summary->split_names[s].c_str(), x.videos, x.segments,
                x.samples, x.samples ? 100.0 * x.positives / x.samples : 0.0, x.shifted_samples, x.bayes_auc);
  }
  return 0;
}
