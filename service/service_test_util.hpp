// Helpers shared by the service's unit tests: the golden fixture bundle, its input rows as
// FeatureFrames, and an in-memory IntentSink.
// Thread safety: MemorySink::publish may be called from several workers; the rest is test-thread only.
#pragma once

#include <cmath>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/idl/curbside.h"
#include "curbside/model/sample_csv.hpp"
#include "curbside/service/intent_sink.hpp"
#include "curbside/service/model_registry.hpp"

namespace curbside::service::testing {

inline std::string golden_bundle() { return std::string(CURBSIDE_TEST_DATA_DIR) + "/model/golden/bundle"; }
inline std::string golden_inputs() { return std::string(CURBSIDE_TEST_DATA_DIR) + "/model/golden/inputs.csv"; }

// Rows of the golden inputs the engine accepts (the file also holds deliberately bad rows: an
// unparsable cell, values whose interaction product overflows).
inline std::vector<int> good_rows(const SampleTable& t) {
  std::vector<int> rows;
  for (int r = 0; r < t.rows(); ++r) {
    bool good = t.errors[static_cast<size_t>(r)].empty();
    for (int s = 0; s < 3 && good; ++s) {
      for (int i = 0; i < t.dims[s]; ++i) {
        const float x = t.values[s][static_cast<size_t>(r * t.dims[s] + i)];
        good = good && std::isfinite(x) &&
               std::fabs(x) < 100.0f;  // the golden rows of extreme values are refused (engine input range)
      }
    }
    if (good) rows.push_back(r);
  }
  return rows;
}

// Row used for pedestrian index i (wrapping over the good rows).
inline int golden_row(const SampleTable& t, int i) {
  static const std::vector<int> rows = good_rows(t);
  return rows[static_cast<size_t>(i) % rows.size()];
}

// A frame of `n` pedestrians taken from the good golden input rows starting at `first_row` (wrapping).
inline msg::FeatureFrame frame_from_table(const SampleTable& t, uint64_t schema_hash, uint32_t vehicle, uint64_t seq,
                                          int first_row, int n) {
  msg::FeatureFrame f;
  f.vehicle_id(vehicle);
  f.frame_seq(seq);
  f.schema_hash(schema_hash);
  f.source_stamp_ns(0);
  for (int k = 0; k < n; ++k) {
    const int r = golden_row(t, first_row + k);
    msg::PedestrianFeatures p;
    p.track_id(static_cast<uint32_t>(1000 + k));
    std::vector<float>* dst[3] = {&p.attention(), &p.positional(), &p.situational()};
    for (int s = 0; s < 3; ++s) {
      const float* src = t.values[s].data() + static_cast<size_t>(r) * static_cast<size_t>(t.dims[s]);
      dst[s]->assign(src, src + t.dims[s]);
    }
    f.pedestrians().push_back(p);
  }
  return f;
}

// The golden bundle served by a registry, its current generation and its input rows: where the
// worker, dispatcher and help-board tests start.
class GoldenServiceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    auto r = ModelRegistry::create(golden_bundle());
    ASSERT_TRUE(r.ok()) << r.status().to_string();
    registry_ = std::move(*r);
    model_ = registry_->current();
    auto t = read_sample_csv(golden_inputs(), model_->model->schema());
    ASSERT_TRUE(t.ok()) << t.status().to_string();
    table_ = std::move(*t);
  }

  std::unique_ptr<ModelRegistry> registry_;
  std::shared_ptr<const ModelGeneration> model_;
  SampleTable table_;
};

class MemorySink : public IntentSink {
 public:
  bool publish(msg::IntentFrame& frame) noexcept override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!record_) return true;
    got_.push_back(frame);
    return true;
  }
  void set_recording(bool on) {
    std::lock_guard<std::mutex> lock(mutex_);
    record_ = on;
  }
  std::vector<msg::IntentFrame> got() {
    std::lock_guard<std::mutex> lock(mutex_);
    return got_;
  }

 private:
  std::mutex mutex_;
  bool record_ = true;
  std::vector<msg::IntentFrame> got_;
};

}  // namespace curbside::service::testing
