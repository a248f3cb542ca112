// curbside-infer: offline batch inference of a model bundle over raw stream values.
//   curbside-infer --model BUNDLE --input samples.csv --output out.csv [--batch 256] [--mu]
//   curbside-infer --model BUNDLE --input FEATURE_DATASET_DIR [--split test] --output out.csv
// CSV input: header of schema feature names (+ optional id). A feature dataset directory is read
// with data/feature_dataset.hpp; its schema hash must equal the model's. One output row per
// sample with every engine output; bad rows are reported by row number and field and answered
// with status invalid_argument (a cell that is not a number, a value that is not finite or is
// more than kMaxScaledInput IQRs from its median) or internal (an output came out non-finite),
// the others normally. Exit: 0 done (even with bad rows), 1 bad or missing file, 2 bad arguments.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/sample_csv.hpp"

namespace {

using namespace curbside;

int usage_error(const std::string& what) {
  std::cerr << "curbside-infer: " << what << " (see --help)\n";
  return 2;
}

int file_error(const Status& st) {
  std::cerr << "curbside-infer: " << st.to_string() << "\n";
  return 1;
}

// An empty path counts as a missing one.
std::string non_empty(const std::string& value) { return value.empty() ? "must not be empty" : ""; }

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-infer: offline batch inference of a model bundle over raw stream values.", "curbside-infer"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.footer(
      "--input FILE.csv: header = the schema's raw feature names (any order), optional 'id'.\n"
      "--input DIR: a feature dataset; all splits unless --split; its schema hash must be the model's.\n"
      "Output columns: row,id,status,error,logit,p_raw,p_cal,crossing,confidence,kl,kl_score,d2,\n"
      "d2_cc,kl_percentile,d2_percentile,d2_cc_percentile,abstain,reason,A_<t>_<u> (16 cross-stream\n"
      "attention weights)[,mu_k]\n"
      "Exit codes: 0 done (even with bad rows), 1 bad or missing file, 2 bad arguments.");
  std::string model_dir, input, output, split;
  int batch = 256;
  bool want_mu = false;
  app.add_option("--model", model_dir, "model bundle directory")->type_name("BUNDLE_DIR")->required()->check(non_empty);
  app.add_option("--input", input, "a CSV of raw samples, or a feature dataset directory (curbside-data extract)")
      ->type_name("FILE_OR_DIR")
      ->required()
      ->check(non_empty);
  app.add_option("--output", output, "output CSV, one row per sample")->type_name("FILE")->required()->check(non_empty);
  app.add_option("--split", split, "only this split of a feature dataset (train, val, test)")->type_name("NAME");
  app.add_option("--batch", batch, "engine batch size (default 256)")->type_name("N")->check(CLI::Range(1, 65536));
  app.add_flag("--mu", want_mu, "also write mu_0..mu_{d_z-1}");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }

  auto model = Model::load(model_dir);
  if (!model) return file_error(model.status());
  const FeatureSchema& schema = (*model)->schema();
  const int d_z = want_mu ? (*model)->dims().d_z : 0;

  // Gather the samples: ids, per-row parse errors, and RawSample views.
  std::vector<std::string> ids, errors;
  std::vector<RawSample> samples;
  SampleTable table;
  data::FeatureDataset dataset;
  std::error_code ec;
  if (std::filesystem::is_directory(input, ec)) {
    auto ds = data::load_feature_dataset(input);
    if (!ds) return file_error(ds.status());
    dataset = std::move(ds.value());
    if (dataset.schema.hash() != schema.hash()) {
      return file_error(invalid_argument(input + ": feature schema hash " + std::to_string(dataset.schema.hash()) +
                                         " (" + dataset.schema.version() + ") differs from the model's " +
                                         std::to_string(schema.hash()) + " (" + schema.version() + ")"));
    }
    bool found = split.empty();
    for (const auto& sp : dataset.splits) {
      if (!split.empty() && sp.name != split) continue;
      found = true;
      const int da = schema.dim(Stream::attention), dp = schema.dim(Stream::positional),
                dsit = schema.dim(Stream::situational);
      for (int64_t r = 0; r < sp.n; ++r) {
        const auto& k = r < static_cast<int64_t>(sp.keys.size()) ? sp.keys[r] : data::SampleKey{};
        ids.push_back(sp.name + "/" + k.video + "/" + k.track + "/" + std::to_string(k.frame));
        errors.emplace_back();
        samples.push_back({sp.attention.data() + r * da, da, sp.positional.data() + r * dp, dp,
                           sp.situational.data() + r * dsit, dsit});
      }
    }
    if (!found) return usage_error("--split '" + split + "' is not in " + input);
  } else {
    if (!split.empty()) return usage_error("--split applies only to a feature dataset directory");
    auto t = read_sample_csv(input, schema);
    if (!t) return file_error(t.status());
    table = std::move(t.value());
    for (int r = 0; r < table.rows(); ++r) {
      ids.push_back(table.ids[r]);
      errors.push_back(table.errors[r]);
      samples.push_back(table.sample(r));
    }
  }

  std::ofstream out(output, std::ios::trunc);
  if (!out) return file_error(unavailable(output + ": cannot open for writing"));
  out << output_csv_header(d_z);
  auto ws = Workspace::create(**model, batch);
  if (!ws) return file_error(ws.status());
  std::vector<PedestrianOutput> results(static_cast<size_t>(batch));
  InferOptions options;
  options.want_mu = want_mu;
  int n_bad = 0;
  const int n = static_cast<int>(samples.size());
  for (int b0 = 0; b0 < n; b0 += batch) {
    const int nb = std::min(batch, n - b0);
    if ((*model)->infer(samples.data() + b0, nb, *ws, results.data(), options) != ErrorCode::ok) {
      return file_error(internal_error("engine refused a batch of " + std::to_string(nb)));
    }
    for (int i = 0; i < nb; ++i) {
      const int r = b0 + i;
      std::string err = errors[r];
      if (err.empty() && results[i].status != ErrorCode::ok) {
        err = "row " + std::to_string(r + 1) + ": " + describe(results[i].error, schema);
      }
      if (!err.empty()) {
        ++n_bad;
        std::cerr << "curbside-infer: " << input << ": " << err << "\n";
      }
      out << output_csv_row(r + 1, ids[r], results[i], err, want_mu ? ws->mu(i) : nullptr, d_z);
    }
  }
  out.close();
  if (!out) return file_error(internal_error(output + ": write error"));
  std::cerr << "curbside-infer: " << n << " rows, " << n_bad << " rejected -> " << output << "\n";
  return 0;
}
