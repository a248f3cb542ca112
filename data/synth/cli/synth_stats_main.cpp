// curbside-synth-stats: label statistics of the real val GT next to a synthetic tree's split.
//   curbside-synth-stats --real GT.json --synth ROOT [--split val]
#include <cstdio>
#include <string>

#include "data/synth/label_statistics.hpp"

int main(int argc, char** argv) {
  std::string real, synth, split = "val";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--help" || a == "-h") {
      std::printf("usage: curbside-synth-stats --real GT.json --synth ROOT [--split val]\n"
                  "  Prints a markdown table: the official GT file's label statistics next to the\n"
                  "  synthetic sidecar ROOT/synthetic_truth.json restricted to --split.\n");
      return 0;
    }
    if (i + 1 >= argc) {
      std::fprintf(stderr, "curbside-synth-stats: %s needs a value\n", a.c_str());
      return 2;
    }
    if (a == "--real") {
      real = argv[++i];
    } else if (a == "--synth") {
      synth = argv[++i];
    } else if (a == "--split") {
      split = argv[++i];
    } else {
      std::fprintf(stderr, "curbside-synth-stats: unknown argument '%s'\n", a.c_str());
      return 2;
    }
  }
  if (real.empty() || synth.empty()) {
    std::fprintf(stderr, "curbside-synth-stats: --real and --synth are required\n");
    return 2;
  }
  auto r = curbside::data::synth::statistics_of_gt_file(real);
  if (!r) {
    std::fprintf(stderr, "curbside-synth-stats: %s\n", r.status().to_string().c_str());
    return 1;
  }
  auto s = curbside::data::synth::statistics_of_sidecar(synth + "/synthetic_truth.json", split);
  if (!s) {
    std::fprintf(stderr, "curbside-synth-stats: %s\n", s.status().to_string().c_str());
    return 1;
  }
  std::printf("%s", curbside::data::synth::format_side_by_side(*r, *s).c_str());
  return 0;
}
