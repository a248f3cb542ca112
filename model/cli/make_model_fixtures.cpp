// curbside-make-model-fixtures: regenerates the checked-in model fixtures under
// tests/fixtures/model/: tiny (valid bundle), corrupt_checksum (one weight byte flipped) and
// golden/ (a small bundle, raw inputs, and expected outputs computed by reference_forward, the
// independent double-precision implementation; never by the engine). Deterministic: running it
// again must leave `git status` clean.
//   curbside-make-model-fixtures --out tests/fixtures/model
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <random>
#include <string>

#include <CLI/CLI.hpp>

#include "curbside/base/safetensors.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/model/random_bundle.hpp"
#include "curbside/model/reference_forward.hpp"
#include "curbside/model/sample_csv.hpp"

namespace {

int usage_error(const std::string& what) {
  std::cerr << "curbside-make-model-fixtures: " << what << " (see --help)\n";
  return 2;
}

// An empty path counts as a missing one (it would name the current or the root directory).
std::string non_empty(const std::string& value) { return value.empty() ? "must not be empty" : ""; }

int fail(const curbside::Status& st) {
  std::cerr << "curbside-make-model-fixtures: " << st.to_string() << "\n";
  return 1;
}

std::string g17(double v) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

std::string g9(float v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.9g", static_cast<double>(v));
  return buf;
}

// The engine's input-range rule, applied here from the bundle's scaler tensors (not by the
// engine): the first raw value, in schema order, with |(x - median) / iqr| > kMaxScaledInput
// (iqr 0 read as 1), as the InputError the engine reports; none if every value is in range.
bool out_of_range(const curbside::Bundle& b, const curbside::RawSample& s, curbside::InputError* e) {
  using namespace curbside;
  const float* raw[3] = {s.attention, s.positional, s.situational};
  const int n[3] = {s.n_attention, s.n_positional, s.n_situational};
  for (int st = 0; st < kNumRawStreams; ++st) {
    const std::string sn = short_name(static_cast<Stream>(st));
    const auto& median = b.tensors.at("scaler." + sn + ".median").data;
    const auto& iqr = b.tensors.at("scaler." + sn + ".iqr").data;
    for (int i = 0; i < n[st]; ++i) {
      if (!std::isfinite(raw[st][i])) return false;  // non_finite comes first
      const float scaled = (raw[st][i] - median[i]) / (iqr[i] == 0.0f ? 1.0f : iqr[i]);
      if (std::fabs(scaled) > kMaxScaledInput) {
        *e = InputError();
        e->problem = InputProblem::out_of_range;
        e->stream = static_cast<Stream>(st);
        e->index = i;
        e->value = raw[st][i];
        e->scaled = scaled;
        e->bound = kMaxScaledInput;
        return true;
      }
    }
  }
  return false;
}

// golden/: bundle d=16 h=4 L=2 ff=64 d_z=4, abstain threshold 1.2; 24 input rows: 18 random, 3
// extreme, 3 bad. Rows 19
// (±1e4, thousands of IQRs) and 24 (1e30) are refused as out of range (kMaxScaledInput).
curbside::Status write_golden(const std::string& dir) {
  using namespace curbside;
  RandomBundleOptions o;
  o.d = 16;
  o.heads = 4;
  o.layers = 2;
  o.ff = 64;
  o.d_z = 4;
  o.n_att = 4;
  o.n_pos = 3;
  o.n_sit = 6;
  o.n_int = 3;
  o.seed = 5;
  Bundle b = make_random_bundle(o);
  // An abstain threshold inside the rows' class-conditional D² (0.28..1.54), and a
  // decision threshold 0.48 with an ambiguity margin of 0.005 (their p_cal lie in 0.44..0.53): the
  // golden rows take every decision path, CROSS / NO_CROSS, ambiguous and out of distribution.
  b.config.calibration.abstain_threshold = 1.2f;
  b.config.calibration.threshold = 0.48f;
  b.config.uncertainty.ambiguity_margin = 0.005f;
  CURBSIDE_RETURN_IF_ERROR(save_bundle(b, dir + "/bundle"));

  std::mt19937 gen(2026);
  auto uniform = [&gen]() { return static_cast<float>(gen() >> 8) * (1.0f / 16777216.0f); };
  std::vector<std::string> names;  // CSV header in schema order, streams a, p, s
  for (int s = 0; s < kNumRawStreams; ++s) {
    for (int i = 0; i < b.schema.dim(static_cast<Stream>(s)); ++i)
      names.push_back(b.schema.feature(static_cast<Stream>(s), i).name);
  }
  const int n_rows = 24;
  std::vector<std::vector<std::string>> cells(n_rows, std::vector<std::string>(names.size()));
  std::vector<std::string> expected_error(n_rows);
  for (int r = 0; r < n_rows; ++r) {
    for (size_t c = 0; c < names.size(); ++c) {
      float v = (2.0f * uniform() - 1.0f) * 4.0f;
      if (r == 18) v = (c % 2 ? -1e4f : 1e4f);
      if (r == 19) v = 1e-30f;
      if (r == 20) v = 0.0f;
      cells[r][c] = g9(v);
    }
  }
  // Bad rows. sit_2 is situational[2]; pair 0 is att_0*pos_0 (make_random_schema).
  cells[21][names.size() - 4] = "nan";
  expected_error[21] = "sit_2 (situational[2]) is NaN";
  cells[22][1] = "abc";
  expected_error[22] = "row 23: field att_1: 'abc' is not a number";
  // att_0 = pos_0 = 1e30: refused at att_0 (out of range) before their product, pair 0, overflows.
  cells[23][0] = "1e30";
  cells[23][4] = "1e30";

  std::string csv = "id";
  for (const auto& n : names) csv += "," + n;
  csv += "\n";
  for (int r = 0; r < n_rows; ++r) {
    csv += "ped_" + std::to_string(r + 1);
    for (const auto& c : cells[r]) csv += "," + c;
    csv += "\n";
  }
  CURBSIDE_RETURN_IF_ERROR(write_file_bytes(dir + "/inputs.csv", csv));

  // Expected outputs: reference_forward on exactly the floats the CSV holds.
  auto table = parse_sample_csv(csv, b.schema, "inputs.csv");
  if (!table) return table.status();
  std::string out;
  for (const auto& c : output_columns(0)) out += (out.empty() ? "" : ",") + c;
  out += "\n";
  for (int r = 0; r < n_rows; ++r) {
    out += std::to_string(r + 1) + "," + table->ids[r] + ",";
    const RawSample s = table->sample(r);
    std::vector<float> a(s.attention, s.attention + s.n_attention), p(s.positional, s.positional + s.n_positional),
        si(s.situational, s.situational + s.n_situational);
    auto ref = reference_forward(b, a, p, si);
    InputError range;
    const bool refused = table->errors[r].empty() && out_of_range(b, s, &range);
    if (refused) expected_error[r] = describe(range, b.schema);
    if (!expected_error[r].empty()) {
      if (ref.ok() && r != 22 && !refused) {
        return internal_error("golden row " + std::to_string(r + 1) + " should be rejected");
      }
      out += "invalid_argument," + expected_error[r] + std::string(16 + 14, ',') + "\n";
      continue;
    }
    if (!ref.ok()) return ref.status();
    const ReferenceOutput& o = *ref;
    out += "ok,";
    for (double v : {o.logit, o.p_raw, o.p_cal}) out += "," + g17(v);
    out += std::string(",") + (o.crossing ? "1" : "0");
    for (double v :
         {o.confidence, o.kl, o.kl_score, o.d2, o.d2_cc, o.kl_percentile, o.d2_percentile, o.d2_cc_percentile}) {
      out += "," + g17(v);
    }
    out += std::string(",") + (o.abstain ? "1" : "0") + "," + to_string(o.reason);
    for (int t = 0; t < 4; ++t)
      for (int u = 0; u < 4; ++u) out += "," + g17(o.attention[t][u]);
    out += "\n";
  }
  return write_file_bytes(dir + "/expected.csv", out);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "curbside-make-model-fixtures: writes DIR/tiny (valid bundle, make_random_bundle seed 1),\n"
      "DIR/corrupt_checksum (the same bundle with one weight byte flipped) and DIR/golden (a small\n"
      "bundle, raw inputs and the outputs reference_forward computes for them).",
      "curbside-make-model-fixtures"};
  app.option_defaults()->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);  // a repeated option: the last wins
  app.footer("Exit codes: 0 written, 1 a file could not be written, 2 bad arguments.");
  std::string out;
  app.add_option("--out", out, "fixture directory, normally tests/fixtures/model")
      ->type_name("DIR")
      ->required()
      ->check(non_empty);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    return usage_error(e.what());
  }

  const curbside::Bundle tiny = curbside::make_random_bundle(curbside::RandomBundleOptions{});
  if (auto st = curbside::save_bundle(tiny, out + "/tiny"); !st.ok()) return fail(st);

  // corrupt_checksum: identical model.json, one bit of the last weight byte flipped.
  const std::string corrupt = out + "/corrupt_checksum";
  std::error_code ec;
  std::filesystem::create_directories(corrupt, ec);
  auto json = curbside::read_file_bytes(out + "/tiny/model.json");
  auto weights = curbside::read_file_bytes(out + "/tiny/model.safetensors");
  if (!json) return fail(json.status());
  if (!weights) return fail(weights.status());
  std::string flipped = *weights;
  flipped[flipped.size() - 5] = static_cast<char>(flipped[flipped.size() - 5] ^ 0x10);
  if (auto st = curbside::write_file_bytes(corrupt + "/model.json", *json); !st.ok()) return fail(st);
  if (auto st = curbside::write_file_bytes(corrupt + "/model.safetensors", flipped); !st.ok()) return fail(st);
  if (auto st = write_golden(out + "/golden"); !st.ok()) return fail(st);
  std::cout << "wrote " << out << "/tiny, " << corrupt << " and " << out << "/golden\n";
  return 0;
}
