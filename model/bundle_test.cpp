#include "curbside/model/bundle.hpp"

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "curbside/base/sha256.hpp"
#include "curbside/model/random_bundle.hpp"
#include "curbside/model/tensor_names.hpp"

namespace curbside {
namespace {

const std::string kFixtures = std::string(CURBSIDE_TEST_DATA_DIR) + "/model";

std::string temp_dir(const std::string& name) {
  const std::string dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/bundle_test/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// Writes a bundle WITHOUT the save-time checks (so broken bundles can be built), with a correct
// checksum unless the caller breaks it; `edit` may change model.json.
template <typename Edit>
void write_unchecked(const Bundle& b, const std::string& dir, Edit edit) {
  SafetensorsFile f;
  f.tensors = b.tensors;
  auto bytes = serialize_safetensors(f);
  ASSERT_TRUE(bytes.ok()) << bytes.status().to_string();
  ASSERT_TRUE(write_file_bytes(dir + "/model.safetensors", *bytes).ok());
  auto j = bundle_json(b);
  j["weights"]["sha256"] = sha256_hex(*bytes);
  edit(j);
  ASSERT_TRUE(write_file_bytes(dir + "/model.json", j.dump(2)).ok());
}
void write_unchecked(const Bundle& b, const std::string& dir) {
  write_unchecked(b, dir, [](nlohmann::json&) {});
}

Bundle tiny() { return make_random_bundle(RandomBundleOptions{}); }

TEST(Bundle, CheckedInTinyFixtureLoads) {
  auto b = load_bundle(kFixtures + "/tiny");
  ASSERT_TRUE(b.ok()) << b.status().to_string();
  EXPECT_EQ(b->config.dims.d, 8);
  EXPECT_EQ(b->config.dims.heads, 2);
  EXPECT_EQ(b->config.dims.layers, 1);
  EXPECT_EQ(b->config.dims.d_z, 4);
  EXPECT_EQ(b->config.dims.in, (std::array<int, 4>{3, 2, 5, 2}));
  EXPECT_EQ(b->schema.dim(Stream::situational), 5);
  EXPECT_FLOAT_EQ(b->config.calibration.tau, 1.25f);
  EXPECT_EQ(b->tensors.size(), expected_tensors(b->config.dims).size());
  EXPECT_EQ(b->weights_sha256.size(), 64u);
}

TEST(Bundle, CheckedInTinyFixtureIsReproducedByTheGenerator) {
  // The fixture was written by curbside-make-model-fixtures from make_random_bundle(seed 1).
  auto b = load_bundle(kFixtures + "/tiny");
  ASSERT_TRUE(b.ok());
  const Bundle fresh = tiny();
  EXPECT_EQ(b->tensors.at("head.l0.weight").data, fresh.tensors.at("head.l0.weight").data);
  const std::string dir = temp_dir("regen");
  std::string sha;
  ASSERT_TRUE(save_bundle(fresh, dir, &sha).ok());
  EXPECT_EQ(sha, b->weights_sha256);
}

TEST(Bundle, CheckedInCorruptFixtureFailsTheChecksum) {
  auto b = load_bundle(kFixtures + "/corrupt_checksum");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(b.status().message().find("corrupt_checksum/model.safetensors: SHA-256 "), std::string::npos)
      << b.status().message();
  EXPECT_NE(b.status().message().find("does not match model.json weights.sha256"), std::string::npos);
}

TEST(Bundle, SaveThenLoadRoundTrips) {
  const Bundle b = tiny();
  const std::string dir = temp_dir("roundtrip");
  ASSERT_TRUE(save_bundle(b, dir).ok());
  auto back = load_bundle(dir);
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  EXPECT_EQ(back->config.dims, b.config.dims);
  EXPECT_EQ(back->schema.hash(), b.schema.hash());
  EXPECT_EQ(back->config.calibration.threshold, b.config.calibration.threshold);
  EXPECT_EQ(back->config.calibration.maha_lambda, b.config.calibration.maha_lambda);
  EXPECT_EQ(back->provenance, b.provenance);
  EXPECT_EQ(back->extractor_state, b.extractor_state);
  for (const auto& [name, t] : b.tensors) EXPECT_EQ(back->tensors.at(name).data, t.data) << name;
}

TEST(Bundle, MissingDirectoryIsNotFound) {
  auto b = load_bundle(kFixtures + "/no_such_bundle");
  ASSERT_FALSE(b.ok());
  EXPECT_EQ(b.status().code(), ErrorCode::not_found);
  EXPECT_NE(b.status().message().find("no_such_bundle/model.json: cannot open"), std::string::npos);
}

TEST(Bundle, RejectsTruncatedWeightsByChecksum) {
  const std::string dir = temp_dir("truncated");
  ASSERT_TRUE(save_bundle(tiny(), dir).ok());
  auto bytes = *read_file_bytes(dir + "/model.safetensors");
  ASSERT_TRUE(write_file_bytes(dir + "/model.safetensors", bytes.substr(0, bytes.size() - 100)).ok());
  auto b = load_bundle(dir);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("model.safetensors: SHA-256"), std::string::npos);
}

TEST(Bundle, RejectsTruncatedWeightsEvenWithAMatchingChecksum) {
  const std::string dir = temp_dir("truncated_resummed");
  ASSERT_TRUE(save_bundle(tiny(), dir).ok());
  auto bytes = *read_file_bytes(dir + "/model.safetensors");
  bytes.resize(bytes.size() - 100);
  ASSERT_TRUE(write_file_bytes(dir + "/model.safetensors", bytes).ok());
  auto j = nlohmann::json::parse(*read_file_bytes(dir + "/model.json"));
  j["weights"]["sha256"] = sha256_hex(bytes);
  ASSERT_TRUE(write_file_bytes(dir + "/model.json", j.dump()).ok());
  auto b = load_bundle(dir);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.status().message().find("exceed the data buffer"), std::string::npos) << b.status().message();
  EXPECT_NE(b.status().message().find("file truncated"), std::string::npos);
}

TEST(Bundle, RejectsWrongShapeNamingTensorAndBothShapes) {
  Bundle b = tiny();
  b.tensors["enc.att.t1.weight"] = Tensor{{8, 2}, std::vector<float>(16, 0.1f)};
  const std::string dir = temp_dir("wrong_shape");
  write_unchecked(b, dir);
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(r.status().message(), dir + "/model.safetensors: tensor enc.att.t1.weight has shape [8,2], expected [8,3]");
}

TEST(Bundle, RejectsNaNWeightNamingTheElement) {
  Bundle b = tiny();
  b.tensors["head.r2.weight"].data[1 * 16 + 5] = std::numeric_limits<float>::quiet_NaN();  // [d, 2d] = [8,16]
  const std::string dir = temp_dir("nan");
  write_unchecked(b, dir);
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), dir + "/model.safetensors: tensor head.r2.weight[1,5] is NaN");
}

TEST(Bundle, RejectsMissingAndExtraTensors) {
  Bundle b = tiny();
  b.tensors.erase("maha.class_precision");
  const std::string dir = temp_dir("missing");
  write_unchecked(b, dir);
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::not_found);
  EXPECT_EQ(r.status().message(), dir + "/model.safetensors: tensor maha.class_precision is missing");

  Bundle e = tiny();
  e.tensors["head.q1.bias"] = Tensor{{16}, std::vector<float>(16, 0.0f)};
  const std::string dir2 = temp_dir("extra");
  write_unchecked(e, dir2);
  auto r2 = load_bundle(dir2);
  ASSERT_FALSE(r2.ok());
  EXPECT_EQ(r2.status().message(),
            dir2 + "/model.safetensors: unexpected tensor head.q1.bias (not in MODEL.md §8 for these dims)");
}

TEST(Bundle, RejectsUnsupportedFormatVersion) {
  const std::string dir = temp_dir("version");
  write_unchecked(tiny(), dir, [](nlohmann::json& j) { j["format_version"] = 3; });
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), dir + "/model.json: format_version 3 is not supported (this build reads 2)");
}

TEST(Bundle, RefusesAVersion1BundleSayingWhatItLacks) {
  const std::string dir = temp_dir("version1");
  write_unchecked(tiny(), dir, [](nlohmann::json& j) {
    j["format_version"] = 1;
    j.erase("uncertainty");
  });
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument);
  EXPECT_EQ(r.status().message(), dir +
                                      "/model.json: format_version 1 is not supported (this build reads 2): a "
                                      "version-1 bundle has no uncertainty section (reference quantiles, ambiguity "
                                      "margin); `curbside-model fit-uncertainty BUNDLE --features DIR` adds it");
  // A refit reads it, with no uncertainty section.
  auto refit = load_bundle(dir, UncertaintySection::ignored);
  ASSERT_TRUE(refit.ok()) << refit.status().to_string();
  EXPECT_TRUE(refit->config.uncertainty.empty());
  EXPECT_EQ(check_bundle(*refit).message(),
            "bundle: uncertainty: not fitted (no reference quantile tables or ambiguity margin; fit_uncertainty)");
}

TEST(Bundle, RejectsAMissingOrCorruptUncertaintySectionNamingTheField) {
  struct Case {
    const char* what;
    std::function<void(nlohmann::json&)> edit;
    std::string message;  // after "<dir>/model.json: "
  };
  const std::vector<Case> cases = {
      {"missing", [](nlohmann::json& j) { j.erase("uncertainty"); },
       "uncertainty is missing (format_version 2 needs the reference quantiles and thresholds)"},
      {"not an object", [](nlohmann::json& j) { j["uncertainty"] = 3; }, "uncertainty must be an object"},
      {"no split", [](nlohmann::json& j) { j["uncertainty"].erase("split"); }, "uncertainty.split must be a string"},
      {"n zero", [](nlohmann::json& j) { j["uncertainty"]["n"] = 0; }, "uncertainty.n: 0 must be >= 1"},
      {"no ambiguity margin", [](nlohmann::json& j) { j["uncertainty"]["ambiguity"].erase("margin"); },
       "uncertainty.ambiguity.margin must be a number"},
      {"a confidence threshold of the gate before the margin",
       [](nlohmann::json& j) {
         j["uncertainty"]["ambiguity"].erase("margin");
         j["uncertainty"]["ambiguity"]["threshold"] = 0.64;
       },
       "uncertainty.ambiguity.margin: missing (the bundle's ambiguity gate predates the decision margin; refit it: "
       "curbside-model fit-uncertainty BUNDLE --features DIR)"},
      {"negative ambiguity margin", [](nlohmann::json& j) { j["uncertainty"]["ambiguity"]["margin"] = -0.2; },
       "uncertainty.ambiguity.margin: -0.200000 must be in [0, 1] (a distance of p_cal from the decision threshold)"},
      {"coverage 0", [](nlohmann::json& j) { j["uncertainty"]["ambiguity"]["coverage"] = 0; },
       "uncertainty.ambiguity.coverage: 0.000000 must be in (0, 1]"},
      {"no d2 table", [](nlohmann::json& j) { j["uncertainty"]["quantiles"].erase("d2"); },
       "uncertainty.quantiles.d2 must be an array of numbers"},
      {"a knot that is text", [](nlohmann::json& j) { j["uncertainty"]["quantiles"]["kl"][7] = "NaN"; },
       "uncertainty.quantiles.kl[7] must be a number"},
      {"one knot", [](nlohmann::json& j) { j["uncertainty"]["quantiles"]["d2_cc"] = {1.0}; },
       "uncertainty.quantiles.d2_cc: 1 knots, expected 2..4097"},
      {"knots out of order", [](nlohmann::json& j) { j["uncertainty"]["quantiles"]["d2"][5] = -1.0; },
       "uncertainty.quantiles.d2: knot 5 = -1.000000 is below knot 4 = 0.096000 (knots must be non-decreasing)"},
  };
  for (const auto& c : cases) {
    const std::string dir = temp_dir("uncertainty");
    write_unchecked(tiny(), dir, c.edit);
    auto r = load_bundle(dir);
    ASSERT_FALSE(r.ok()) << c.what;
    EXPECT_EQ(r.status().code(), ErrorCode::invalid_argument) << c.what;
    EXPECT_EQ(r.status().message(), dir + "/model.json: " + c.message) << c.what;
  }
}

TEST(Bundle, SaveBundleJsonRewritesModelJsonAndKeepsTheWeights) {
  const std::string dir = temp_dir("json_only");
  std::string sha;
  ASSERT_TRUE(save_bundle(tiny(), dir, &sha).ok());
  auto weights_before = read_file_bytes(dir + "/model.safetensors");
  auto b = load_bundle(dir);
  ASSERT_TRUE(b.ok());
  b->config.uncertainty.ambiguity_margin = 0.25f;
  ASSERT_TRUE(save_bundle_json(*b, dir).ok());
  auto again = load_bundle(dir);
  ASSERT_TRUE(again.ok()) << again.status().to_string();
  EXPECT_EQ(again->config.uncertainty.ambiguity_margin, 0.25f);
  EXPECT_EQ(again->weights_sha256, sha);
  EXPECT_EQ(*read_file_bytes(dir + "/model.safetensors"), *weights_before);
  // Weights that are not the bundle's: refused, nothing written.
  Bundle other = *b;
  other.weights_sha256 = std::string(64, '0');
  const Status st = save_bundle_json(other, dir);
  EXPECT_EQ(st.code(), ErrorCode::invalid_argument);
  EXPECT_NE(st.message().find("is not the bundle's weights_sha256 0000"), std::string::npos) << st.message();
}

TEST(Bundle, RejectsSchemaHashMismatch) {
  const std::string dir = temp_dir("schema_hash");
  write_unchecked(tiny(), dir, [](nlohmann::json& j) { j["feature_schema"]["hash"] = 42u; });
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("model.json: feature_schema.hash does not match"), std::string::npos)
      << r.status().message();
}

TEST(Bundle, RejectsSchemaThatDisagreesWithDims) {
  // The schema loses a situational feature; the dims (and tensors) still say 5.
  Bundle b = tiny();
  const std::string dir = temp_dir("schema_dims");
  write_unchecked(b, dir, [](nlohmann::json& j) {
    auto& f = j["feature_schema"]["features"];
    for (size_t i = 0; i < f.size(); ++i) {
      if (f[i]["name"] == "sit_4") {
        f.erase(i);
        break;
      }
    }
    j["feature_schema"].erase("hash");
  });
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(),
            dir + "/model.json: dims.inputs.sit = 5 but feature_schema has 4 situational features");
}

TEST(Bundle, RejectsBadCalibration) {
  const std::string dir = temp_dir("calibration");
  write_unchecked(tiny(), dir, [](nlohmann::json& j) { j["calibration"]["threshold"] = 1.5; });
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.status().message().find("model.json: calibration.threshold: 1.5"), std::string::npos)
      << r.status().message();
}

TEST(Bundle, RejectsNegativeIqr) {
  Bundle b = tiny();
  b.tensors["scaler.pos.iqr"].data[0] = -1.0f;
  const std::string dir = temp_dir("iqr");
  write_unchecked(b, dir);
  auto r = load_bundle(dir);
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.status().message(), dir + "/model.safetensors: tensor scaler.pos.iqr[0] is negative (an IQR is >= 0)");
}

TEST(Bundle, SaveRefusesAnInvalidBundle) {
  Bundle b = tiny();
  b.tensors["stream_emb"].data[0] = std::numeric_limits<float>::infinity();
  auto st = save_bundle(b, temp_dir("save_invalid"));
  ASSERT_FALSE(st.ok());
  EXPECT_EQ(st.message(), "bundle: tensor stream_emb[0,0] is infinite");
}

}  // namespace
}  // namespace curbside
