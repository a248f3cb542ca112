// Golden test, no LibTorch: the engine on tests/fixtures/model/golden/{bundle,inputs.csv} must
// reproduce expected.csv, which curbside-make-model-fixtures computed with reference_forward
// (the independent double-precision implementation of MODEL.md), within the parity tolerances:
// |Δlogit| <= 1e-4, |Δp| <= 1e-5, |ΔA| <= 1e-5, relative ΔD² (and ΔKL) <= 1e-4; the refused
// rows with the same message.
#include <cmath>
#include <cstdlib>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "curbside/base/safetensors.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/sample_csv.hpp"

namespace curbside {
namespace {

const std::string kGolden = std::string(CURBSIDE_TEST_DATA_DIR) + "/model/golden";

std::vector<std::map<std::string, std::string>> read_csv_rows(const std::string& path) {
  auto text = read_file_bytes(path);
  EXPECT_TRUE(text.ok()) << text.status().to_string();
  std::istringstream in(text.ok() ? *text : std::string());
  std::string line;
  std::vector<std::string> header;
  std::vector<std::map<std::string, std::string>> rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> v;
    std::string c;
    std::istringstream ss(l);
    while (std::getline(ss, c, ',')) v.push_back(c);
    if (!l.empty() && l.back() == ',') v.emplace_back();
    return v;
  };
  std::getline(in, line);
  header = split(line);
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    const auto cells = split(line);
    std::map<std::string, std::string> row;
    for (size_t i = 0; i < header.size(); ++i) row[header[i]] = i < cells.size() ? cells[i] : "";
    rows.push_back(row);
  }
  return rows;
}

double num(const std::map<std::string, std::string>& row, const std::string& key) {
  return std::strtod(row.at(key).c_str(), nullptr);
}

TEST(Golden, EngineReproducesTheReferenceOutputs) {
  auto model = Model::load(kGolden + "/bundle");
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  const FeatureSchema& schema = (*model)->schema();
  auto table = read_sample_csv(kGolden + "/inputs.csv", schema);
  ASSERT_TRUE(table.ok()) << table.status().to_string();
  const int n = table->rows();
  ASSERT_EQ(n, 24);
  std::vector<RawSample> samples(n);
  for (int r = 0; r < n; ++r) samples[r] = table->sample(r);
  auto ws = Workspace::create(**model, n);
  ASSERT_TRUE(ws.ok());
  std::vector<PedestrianOutput> out(n);
  ASSERT_EQ((*model)->infer(samples.data(), n, *ws, out.data()), ErrorCode::ok);

  const auto expected = read_csv_rows(kGolden + "/expected.csv");
  ASSERT_EQ(static_cast<int>(expected.size()), n);
  const auto& cal = (*model)->config().calibration;
  int n_ok = 0;
  for (int r = 0; r < n; ++r) {
    const auto& e = expected[r];
    const std::string where = "golden row " + e.at("row");
    EXPECT_EQ(table->ids[r], e.at("id")) << where;
    const std::string error = !table->errors[r].empty()        ? table->errors[r]
                              : out[r].status != ErrorCode::ok ? describe(out[r].error, schema)
                                                               : std::string();
    if (e.at("status") != "ok") {
      EXPECT_EQ(e.at("status"), "invalid_argument");
      EXPECT_EQ(error, e.at("error")) << where;
      continue;
    }
    ++n_ok;
    ASSERT_TRUE(error.empty()) << where << ": " << error;
    const PedestrianOutput& o = out[r];
    EXPECT_NEAR(o.logit, num(e, "logit"), 1e-4) << where;
    EXPECT_NEAR(o.p_raw, num(e, "p_raw"), 1e-5) << where;
    EXPECT_NEAR(o.p_cal, num(e, "p_cal"), 1e-5) << where;
    EXPECT_NEAR(o.confidence, num(e, "confidence"), 1e-5) << where;
    EXPECT_NEAR(o.kl_score, num(e, "kl_score"), 1e-5) << where;
    for (const char* k : {"kl", "d2", "d2_cc"}) {
      const double ref = num(e, k);
      const float got = k[0] == 'k' ? o.kl : (k[2] == '_' ? o.d2_cc : o.d2);
      EXPECT_NEAR(got, ref, 1e-4 * std::max(1.0, std::abs(ref))) << where << " " << k;
    }
    if (std::abs(num(e, "p_cal") - cal.threshold) > 1e-5) {
      EXPECT_EQ(o.crossing, e.at("crossing") == "1") << where;
    }
    EXPECT_NEAR(o.kl_percentile, num(e, "kl_percentile"), 1e-4) << where;
    EXPECT_NEAR(o.d2_percentile, num(e, "d2_percentile"), 1e-4) << where;
    EXPECT_NEAR(o.d2_cc_percentile, num(e, "d2_cc_percentile"), 1e-4) << where;
    const float margin = (*model)->config().uncertainty.ambiguity_margin;
    if (std::abs(num(e, "d2_cc") - cal.abstain_threshold) > 1e-3 &&
        std::abs(std::abs(num(e, "p_cal") - cal.threshold) - margin) > 1e-5) {
      EXPECT_EQ(o.abstain, e.at("abstain") == "1") << where;
      EXPECT_EQ(to_string(o.reason), e.at("reason")) << where;
    }
    const char* s[4] = {"att", "pos", "sit", "int"};
    for (int t = 0; t < 4; ++t) {
      for (int u = 0; u < 4; ++u) {
        EXPECT_NEAR(o.attention[t][u], num(e, std::string("A_") + s[t] + "_" + s[u]), 1e-5) << where;
      }
    }
  }
  // 24 rows, 4 refused: 22 (NaN), 23 (not a number), and out of range (kMaxScaledInput):
  // 19 (±1e4, thousands of IQRs from the median; the reference's KL there exceeds float) and
  // 24 (att_0 = pos_0 = 1e30, refused at att_0 before their product overflows).
  EXPECT_EQ(n_ok, 20);
}

}  // namespace
}  // namespace curbside
