// curbside-synth: writes a synthetic PSI 2.0-style tree with known ground truth (docs/data.md).
//   curbside-synth --out ROOT [--preset tiny|psi2] [--videos N] [--seed S] [--shifted-val]
#include <cstdio>
#include <cstdlib>
#include <string>

#include "curbside/synth/synth_tree.hpp"
#include "curbside/synth/window_posterior.hpp"
#include "curbside/eval/calibration.hpp"
#include "curbside/eval/classification.hpp"

#ifndef CURBSIDE_SHARED_DIR
#define CURBSIDE_SHARED_DIR ""
#endif

namespace {

void usage(FILE* out) {
  std::fprintf(out,
               "usage: curbside-synth --out ROOT [--preset tiny|psi2] [--videos N] [--seed S] [--shifted-val]\n"
               "  Writes ROOT/PSI2.0_TrainVal/{annotations/...,splits/PSI2_split.json} in the PSI 2.0 layout\n"
               "  (key-frame cognitive annotations) and ROOT/synthetic_truth.json (Bayes posterior per sample).\n"
               "  --preset tiny   16 videos (8 train / 4 val / 4 test), for unit tests (default)\n"
               "  --preset psi2   the 193 official video names of PSI2_split.json (108 / 35 / 50)\n"
               "  --videos N      N videos video_0001..N in the official split proportions\n"
               "  --seed S        random seed (default 1); the same seed gives byte-identical trees\n"
               "  --shifted-val   every 5th val video from the shifted family too (default: test only);\n"
               "                  --ablation then scores those videos as well\n"
               "  --ablation      print val Bayes AUC with each evidence source withheld, over all targets and\n"
               "                  per role (ego-relevant, bystanders); writes nothing\n"
               "  --reference     print test AUC and class-1 ECE of the posterior, and of the posterior that\n"
               "                  takes every video for the normal family (what a model that learned the\n"
               "                  normal scenes perfectly would score); writes nothing\n"
               "  --shared DIR    directory holding psi/data/PSI2_split.json (default: the build's CURBSIDE_SHARED_DIR)\n");
}

bool parse_int(const std::string& s, long long* out) {
  if (s.empty()) return false;
  char* end = nullptr;
  *out = std::strtoll(s.c_str(), &end, 10);
  return end && *end == '\0';
}

// What the test split's targets ask: the posterior under each video's own family, and under
// the normal family for every video, on the whole split and on each family.
int print_reference(const curbside::data::synth::SynthConfig& cfg) {
  namespace synth = curbside::data::synth;
  std::vector<synth::PlannedVideo> plan;
  auto videos = synth::sample_videos(cfg, &plan);
  if (!videos) {
    std::fprintf(stderr, "curbside-synth: %s\n", videos.status().to_string().c_str());
    return 1;
  }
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
      std::printf("%-36s %-12s %7zu %8.3f %7.3f %10.4f %7.4f\n",
                  family == synth::PosteriorFamily::own ? "own family (the sidecar's)" : "normal family for every video",
                  group < 0 ? "all" : (group ? "shifted" : "non-shifted"), y.size(), rate / static_cast<double>(y.size()),
                  mean_p / static_cast<double>(y.size()), curbside::eval::auc_roc(p, y), curbside::eval::ece_class1(p, y));
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  curbside::data::synth::SynthConfig cfg;
  cfg.shared_dir = CURBSIDE_SHARED_DIR;
  std::string out;
  bool ablation = false, reference = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](const char* name) -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "curbside-synth: %s needs a value\n", name);
        std::exit(2);
      }
      return argv[++i];
    };
    long long n = 0;
    if (a == "--help" || a == "-h") {
      usage(stdout);
      return 0;
    } else if (a == "--out") {
      out = value("--out");
    } else if (a == "--preset") {
      cfg.preset = value("--preset");
      if (cfg.preset != "tiny" && cfg.preset != "psi2") {
        std::fprintf(stderr, "curbside-synth: --preset: unknown preset '%s' (expected tiny or psi2)\n", cfg.preset.c_str());
        return 2;
      }
    } else if (a == "--videos") {
      const char* v = value("--videos");
      if (!parse_int(v, &n) || n < 3 || n > 9999) {
        std::fprintf(stderr, "curbside-synth: --videos: expected an integer in 3..9999, got '%s'\n", v);
        return 2;
      }
      cfg.n_videos = static_cast<int>(n);
    } else if (a == "--seed") {
      const char* v = value("--seed");
      if (!parse_int(v, &n) || n < 0) {
        std::fprintf(stderr, "curbside-synth: --seed: expected a non-negative integer, got '%s'\n", v);
        return 2;
      }
      cfg.seed = static_cast<uint64_t>(n);
    } else if (a == "--ablation") {
      ablation = true;
    } else if (a == "--reference") {
      reference = true;
    } else if (a == "--shifted-val") {
      cfg.shifted_val = true;
    } else if (a == "--shared") {
      cfg.shared_dir = value("--shared");
    } else {
      std::fprintf(stderr, "curbside-synth: unknown argument '%s' (see --help)\n", a.c_str());
      return 2;
    }
  }
  if (reference) return print_reference(cfg);
  if (ablation) {
    // Bayes AUC on val with one evidence source withheld at a time (no tree is written).
    std::vector<curbside::data::synth::PlannedVideo> plan;
    auto videos = curbside::data::synth::sample_videos(cfg, &plan);
    if (!videos) {
      std::fprintf(stderr, "curbside-synth: %s\n", videos.status().to_string().c_str());
      return 1;
    }
    using curbside::data::synth::EvidenceMask;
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
    using curbside::data::synth::TargetRole;
    std::printf("val bayes_auc    %-16s %8s %13s %11s\n", "evidence", "all", "ego-relevant", "bystanders");
    for (const auto& r : rows) {
      // One posterior pass per row; the roles are subsets of its windows.
      const auto s = curbside::data::synth::bayes_scores(*videos, plan, "val", r.mask);
      std::printf("val bayes_auc    %-16s %8.4f %13.4f %11.4f\n", r.name, s.auc(TargetRole::any), s.auc(TargetRole::ego_relevant),
                  s.auc(TargetRole::bystander));
    }
    return 0;
  }
  if (out.empty()) {
    std::fprintf(stderr, "curbside-synth: --out is required (see --help)\n");
    return 2;
  }
  auto summary = curbside::data::synth::write_synthetic_tree(cfg, out);
  if (!summary) {
    std::fprintf(stderr, "curbside-synth: %s\n", summary.status().to_string().c_str());
    return 1;
  }
  std::printf("wrote %s in %.2f s\n", out.c_str(), summary->seconds);
  std::printf("%-6s %7s %9s %8s %9s %8s %9s\n", "split", "videos", "segments", "samples", "positive", "shifted", "bayes_auc");
  for (size_t s = 0; s < summary->splits.size(); ++s) {
    const auto& x = summary->splits[s];
    std::printf("%-6s %7d %9d %8d %8.1f%% %8d %9.4f\n", summary->split_names[s].c_str(), x.videos, x.segments, x.samples,
                x.samples ? 100.0 * x.positives / x.samples : 0.0, x.shifted_samples, x.bayes_auc);
  }
  return 0;
}
