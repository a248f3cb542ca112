// curbside-model: inspect a model bundle.
//   curbside-model inspect BUNDLE_DIR
// Prints format, dims, parameter count, weights checksum, schema, calibration, Mahalanobis
// ridge, provenance and metrics. Exit: 0 ok, 1 bad or missing bundle, 2 bad arguments.
#include <iostream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "curbside/model/bundle.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/tensor_names.hpp"

namespace {

using namespace curbside;

int usage_error(const std::string& what) {
  std::cerr << "curbside-model: " << what << " (see --help)\n";
  return 2;
}

int inspect(const std::string& dir) {
  auto b = load_bundle(dir);
  if (!b) {
    std::cerr << "curbside-model: " << b.status().to_string() << "\n";
    return 1;
  }
  const ModelDims& m = b->config.dims;
  const Calibration& c = b->config.calibration;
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
  CLI::App app{"curbside-model: inspect a model bundle.", "curbside-model"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.footer("Exit codes: 0 ok, 1 bad or missing bundle, 2 bad arguments.");
  app.require_subcommand(0, 1);  // none is reported below as "missing command"
  std::string bundle_dir;
  CLI::App* inspect_cmd = app.add_subcommand(
      "inspect", "Print dims, parameter count, checksum, feature schema, calibration and provenance.");
  inspect_cmd->add_option("BUNDLE_DIR", bundle_dir, "model bundle directory (model.json, model.safetensors)")
      ->required();
  // Extras are allowed at the top only, so that an unknown command is reported as one.
  inspect_cmd->allow_extras(false);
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
  return usage_error("missing command (inspect)");
}
