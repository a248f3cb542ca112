// curbside-model: inspect a model bundle, or fit its uncertainty reference.
//   curbside-model inspect BUNDLE_DIR
//   curbside-model fit-uncertainty BUNDLE_DIR --features FEATURE_DATASET_DIR [--decided-coverage 0.8]
// inspect prints format, dims, parameter count, weights checksum, schema, calibration, the
// uncertainty reference, Mahalanobis ridge, provenance and metrics. fit-uncertainty runs the
// engine over the feature dataset's validation split (its schema hash must be the bundle's) and rewrites
// BUNDLE_DIR/model.json with the fitted `uncertainty` section (fit_uncertainty), format version
// 2; model.safetensors is not touched, so weights.sha256 stays valid. It also reads a version-1
// bundle. Exit: 0 ok, 1 bad or missing bundle or dataset, 2 bad arguments.
// Links curbside::data for the feature dataset reader (a tool spans the layers it reads).
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/tensor_names.hpp"
#include "curbside/model/uncertainty_fit.hpp"

namespace {

using namespace curbside;

int usage_error(const std::string& what) {
  std::cerr << "curbside-model: " << what << " (see --help)\n";
  return 2;
}

// The table's middle knot (the reference median when it has an odd knot count, as fitted).
float median_knot(const QuantileTable& t) { return t.knots[t.knots.size() / 2]; }

int file_error(const Status& st) {
  std::cerr << "curbside-model: " << st.to_string() << "\n";
  return 1;
}

struct FitArgs {
  std::string bundle_dir, features;
  // The reference is always validation, which holds no shifted scene; test never chooses anything.
  const std::string split = "val";
  UncertaintyFitOptions options;
};

int fit(const FitArgs& a) {
  auto b = load_bundle(a.bundle_dir, UncertaintySection::ignored);
  if (!b) return file_error(b.status());
  auto ds = data::load_feature_dataset(a.features);
  if (!ds) return file_error(ds.status());
  if (ds->schema.hash() != b->schema.hash()) {
    return file_error(invalid_argument(a.features + ": feature schema hash " + std::to_string(ds->schema.hash()) +
                                       " (" + ds->schema.version() + ") differs from the bundle's " +
                                       std::to_string(b->schema.hash()) + " (" + b->schema.version() + ")"));
  }
  const data::FeatureSplit& sp = ds->split(a.split);
  if (sp.n == 0) return file_error(invalid_argument(a.features + ": split '" + a.split + "' is missing or empty"));
  const int na = ds->schema.dim(Stream::attention), np = ds->schema.dim(Stream::positional),
            ns = ds->schema.dim(Stream::situational);
  std::vector<RawSample> samples(static_cast<size_t>(sp.n));
  for (int64_t i = 0; i < sp.n; ++i) {
    samples[static_cast<size_t>(i)] = {sp.attention.data() + i * na,   na, sp.positional.data() + i * np, np,
                                       sp.situational.data() + i * ns, ns};
  }
  UncertaintyFitOptions o = a.options;
  o.split = a.split;
  auto f = fit_uncertainty(*b, samples.data(), sp.n, o);
  if (!f) return file_error(f.status());
  b->config.uncertainty = f->reference;
  if (Status st = save_bundle_json(*b, a.bundle_dir); !st.ok()) return file_error(st);
  const UncertaintyReference& u = f->reference;
  std::cout << "fitted       " << a.features << " split " << a.split << ": " << f->rows << " windows, " << f->refused
            << " refused, " << u.n << " in the tables (" << u.kl.knots.size() << " knots)\n"
            << "out of dist. " << f->out_of_distribution << " (d2_cc > abstain_threshold "
            << b->config.calibration.abstain_threshold << ")\n"
            << "ambiguity    margin " << u.ambiguity_margin << " of p_cal from the decision threshold "
            << b->config.calibration.threshold << ": " << f->ambiguous << " in-distribution windows within it; decided "
            << u.n - f->out_of_distribution - f->ambiguous << " (target coverage " << u.decided_coverage << ")\n"
            << "wrote        " << a.bundle_dir << "/" << kBundleJsonFile << " (weights sha256 " << b->weights_sha256
            << " unchanged)\n";
  return 0;
}

int inspect(const std::string& dir) {
  auto b = load_bundle(dir);
  if (!b) {
    std::cerr << "curbside-model: " << b.status().to_string() << "\n";
    return 1;
  }
  const ModelDims& m = b->config.dims;
  const Calibration& c = b->config.calibration;
  const UncertaintyReference& u = b->config.uncertainty;
  std::cout << "bundle       " << dir << " (format " << kBundleFormatName << " v" << kBundleFormatVersion << ")\n"
            << "weights      " << kBundleWeightsFile << " sha256 " << b->weights_sha256 << "\n"
            << "dims         d=" << m.d << " heads=" << m.heads << " layers=" << m.layers << " ff=" << m.ff
            << " d_z=" << m.d_z << "\n"
            << "inputs       att=" << m.in[0] << " pos=" << m.in[1] << " sit=" << m.in[2] << " int=" << m.in[3] << "\n"
            << "parameters   " << parameter_count(m) << " learned (+ Mahalanobis and scaler statistics), "
            << expected_tensors(m).size() << " tensors\n";
  auto model = Model::from_bundle(*b);
  if (model) {
    std::cout << "engine       " << (*model)->weight_bytes() / 1024 << " KiB packed weights\n";
  }
  std::cout << "schema       " << b->schema.version() << " hash " << b->schema.hash() << "\n";
  for (int s = 0; s < kNumRawStreams; ++s) {
    const auto st = static_cast<Stream>(s);
    std::cout << "  " << to_string(st) << " (" << b->schema.dim(st) << "):";
    for (int i = 0; i < b->schema.dim(st); ++i) std::cout << " " << b->schema.feature(st, i).name;
    std::cout << "\n";
  }
  std::cout << "  interaction (" << b->schema.dim(Stream::interaction) << "):";
  for (int k = 0; k < b->schema.dim(Stream::interaction); ++k) std::cout << " " << b->schema.interaction_name(k);
  std::cout << "\n"
            << "calibration  tau=" << c.tau << " threshold=" << c.threshold
            << " abstain_threshold=" << c.abstain_threshold << " target_coverage=" << c.target_coverage << "\n"
            << "uncertainty  split=" << u.split << " n=" << u.n << " knots=" << u.kl.knots.size()
            << " ambiguity_margin=" << u.ambiguity_margin << " decided_coverage=" << u.decided_coverage << "\n"
            << "  medians    kl=" << median_knot(u.kl) << " d2=" << median_knot(u.d2)
            << " d2_cc=" << median_knot(u.d2_cc) << "\n"
            << "mahalanobis  lambda=" << c.maha_lambda << " class_lambda=" << c.maha_class_lambda << "\n"
            << "provenance   " << b->provenance.dump() << "\n"
            << "metrics      " << b->metrics.dump() << "\n"
            << "extractor    "
            << (b->extractor_state.empty() ? std::string("(none)")
                                           : std::to_string(b->extractor_state.dump().size()) + " bytes of JSON state")
            << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-model: inspect a model bundle, or fit its uncertainty reference.", "curbside-model"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.footer("Exit codes: 0 ok, 1 bad or missing bundle, 2 bad arguments.");
  app.require_subcommand(0, 1);  // none is reported below as "missing command"
  std::string bundle_dir;
  CLI::App* inspect_cmd = app.add_subcommand(
      "inspect", "Print dims, parameter count, checksum, feature schema, calibration and provenance.");
  inspect_cmd->add_option("BUNDLE_DIR", bundle_dir, "model bundle directory (model.json, model.safetensors)")
      ->required();
  FitArgs fa;
  CLI::App* fit_cmd = app.add_subcommand(
      "fit-uncertainty",
      "Fit the reference quantile tables and the ambiguity margin on a feature dataset's split with the "
      "serving engine; rewrite model.json only.");
  fit_cmd->add_option("BUNDLE_DIR", fa.bundle_dir, "model bundle directory (model.json is rewritten)")->required();
  fit_cmd->add_option("--features", fa.features, "feature dataset written by `curbside-data extract`")
      ->type_name("DIR")
      ->required();
  fit_cmd
      ->add_option("--decided-coverage", fa.options.decided_coverage,
                   "fraction of the split's windows left decided by both abstain reasons together, in (0, 1]")
      ->capture_default_str()
      ->check(CLI::Range(0.0f, 1.0f));
  // Extras are allowed at the top only, so that an unknown command is reported as one.
  inspect_cmd->allow_extras(false);
  fit_cmd->allow_extras(false);
  app.allow_extras();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }
  const std::vector<std::string> unknown = app.remaining();
  if (!unknown.empty()) {
    if (unknown[0].rfind('-', 0) == 0) return usage_error("unknown option '" + unknown[0] + "'");
    return usage_error("unknown command '" + unknown[0] + "'");
  }
  if (*inspect_cmd) return inspect(bundle_dir);
  if (*fit_cmd) {
    if (!(fa.options.decided_coverage > 0.0f)) return usage_error("--decided-coverage: must be in (0, 1]");
    return fit(fa);
  }
  return usage_error("missing command (inspect, fit-uncertainty)");
}
