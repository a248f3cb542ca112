// curbside-synth-stats: label statistics of the real val GT next to a synthetic tree's split.
//   curbside-synth-stats --real GT.json --synth ROOT [--split val]
//   curbside-synth-stats --schema-table [--text-dims N]     (markdown table of curbside-features-3)
// Exit codes: 0 printed, 1 unreadable input file, 2 bad command line (or --text-dims the schema refuses).
#include <cstdio>
#include <string>

#include <CLI/CLI.hpp>

#include "curbside/data/feature_table.hpp"
#include "curbside/research/label_statistics.hpp"

namespace {

int print_schema_table(int text_dims) {
  auto schema = curbside::data::build_feature_schema(text_dims);
  if (!schema) {
    std::fprintf(stderr, "curbside-synth-stats: %s\n", schema.status().to_string().c_str());
    return 2;
  }
  std::printf("Schema `%s`, hash `%016llx`.\n\n| stream | # | name | unit | definition |\n|---|---:|---|---|---|\n",
              schema->version().c_str(), static_cast<unsigned long long>(schema->hash()));
  for (curbside::Stream st :
       {curbside::Stream::attention, curbside::Stream::positional, curbside::Stream::situational}) {
    for (int i = 0; i < schema->dim(st); ++i) {
      const auto& f = schema->feature(st, i);
      std::printf("| %s | %d | `%s` | %s | %s |\n", curbside::to_string(st), i, f.name.c_str(), f.unit.c_str(),
                  f.definition.c_str());
    }
  }
  for (int k = 0; k < schema->dim(curbside::Stream::interaction); ++k) {
    std::printf("| interaction | %d | `%s` | product | raw product of the two named features (MODEL.md §1) |\n", k,
                schema->interaction_name(k).c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "curbside-synth-stats: prints a markdown table: the official GT file's label statistics next to\n"
      "the synthetic sidecar ROOT/synthetic_truth.json restricted to --split; or, with --schema-table,\n"
      "the feature schema's table.",
      "curbside-synth-stats"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.footer("Exit codes: 0 printed, 1 unreadable input file, 2 bad command line.");
  std::string real, synth, split = "val";
  bool schema_table = false;
  int text_dims = 32;
  app.add_option("--real", real, "official GT file (e.g. val_intent_gt.json)")->type_name("GT.json");
  app.add_option("--synth", synth, "synthetic tree holding synthetic_truth.json")->type_name("ROOT");
  app.add_option("--split", split, "split of the synthetic tree to compare (default val)");
  app.add_flag("--schema-table", schema_table, "print the feature schema as a markdown table instead");
  app.add_option("--text-dims", text_dims, "text-embedding dimensions of that schema (default 32)")->type_name("N");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-synth-stats: %s (see --help)\n", e.what());
    return 2;
  }
  if (schema_table) return print_schema_table(text_dims);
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
