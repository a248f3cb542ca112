// offline_pipeline: what the observation tests compare curbsided's streamed answers with — a
// random-weights bundle carrying an extractor fitted on the synthetic tree, and the offline
// pipeline's p_cal for every window of a video (FeatureExtractor on the PSI tree's windows, then
// the engine, as `curbside-infer` runs it on the extracted features). Shared by
// tests/service/service_observations_test.cpp and tests/foreign/foreign_observations_test.cpp.
//   auto fx = data::FeatureExtractor::fit(ds, data::Split::train, {});
//   const std::string dir = observations_bundle(*fx, "foreign_observations");
//   auto p_cal = offline_p_cal(ds, *fx, model, busiest_video(ds));   // {track, frame} -> p_cal
// Thread safety: pure functions of their arguments (the bundle directory is per process).
#pragma once

#include <unistd.h>

#include <algorithm>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "curbside/data/feature_extractor.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/random_bundle.hpp"
#include "curbside/model/workspace.hpp"

namespace curbside::testing {

// A random-weights bundle with the real schema and `fx`'s state, saved under the build tree's
// test-tmp/<name>.<pid>; scalers wide enough that no real feature is out of the engine's input
// range. Returns the directory.
inline std::string observations_bundle(const data::FeatureExtractor& fx, const std::string& name) {
  RandomBundleOptions o;
  o.n_att = fx.schema().dim(Stream::attention);
  o.n_pos = fx.schema().dim(Stream::positional);
  o.n_sit = fx.schema().dim(Stream::situational);
  o.n_int = static_cast<int>(fx.schema().pairs().size());
  o.seed = 11;
  Bundle b = make_random_bundle(o);
  b.schema = fx.schema();
  b.extractor_state = fx.state();
  for (const char* s : {"att", "pos", "sit", "int"}) {
    for (float& m : b.tensors.at(std::string("scaler.") + s + ".median").data) m = 0.0f;
    for (float& q : b.tensors.at(std::string("scaler.") + s + ".iqr").data) q = std::string(s) == "int" ? 64.0f : 4.0f;
  }
  const std::string dir =
      std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/" + name + ".bundle." + std::to_string(::getpid());
  const Status st = save_bundle(b, dir);
  EXPECT_TRUE(st.ok()) << st.to_string();
  return dir;
}

// The video of `ds` with the most offline windows.
inline int busiest_video(const data::PsiDataset& ds) {
  std::vector<int> n(ds.videos.size(), 0);
  for (const auto& w : ds.windows) ++n[static_cast<size_t>(w.video)];
  return static_cast<int>(std::max_element(n.begin(), n.end()) - n.begin());
}

// (track id, newest observed frame) -> the offline pipeline's p_cal, for every window of `video`.
inline std::map<std::pair<int, int>, float> offline_p_cal(const data::PsiDataset& ds, const data::FeatureExtractor& fx,
                                                          const Model& model, int video) {
  const auto cache = fx.prepare(ds.videos[static_cast<size_t>(video)]);
  const int dims[3] = {fx.schema().dim(Stream::attention), fx.schema().dim(Stream::positional),
                       fx.schema().dim(Stream::situational)};
  std::map<std::pair<int, int>, float> out;
  auto ws = Workspace::create(model, 1);
  EXPECT_TRUE(ws.ok());
  if (!ws.ok()) return out;
  std::vector<float> v[3];
  for (int s = 0; s < 3; ++s) v[s].resize(static_cast<size_t>(dims[s]));
  for (const data::SampleWindow& w : ds.windows) {
    if (w.video != video) continue;
    fx.extract(data::WindowView(ds, w), cache, v[0].data(), v[1].data(), v[2].data());
    const RawSample sample{v[0].data(), dims[0], v[1].data(), dims[1], v[2].data(), dims[2]};
    PedestrianOutput o;
    EXPECT_EQ(model.infer(&sample, 1, *ws, &o), ErrorCode::ok);
    EXPECT_EQ(o.status, ErrorCode::ok) << describe(o.error);
    const int track = ds.videos[static_cast<size_t>(video)].segments[static_cast<size_t>(w.segment)].track_id;
    out[{track, w.label_frame - 1}] = o.p_cal;
  }
  return out;
}

}  // namespace curbside::testing
