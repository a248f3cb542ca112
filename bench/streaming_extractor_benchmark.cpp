// Featurisation per pedestrian-tick of the streaming extractor (data/streaming_extractor.hpp):
// one vehicle, N pedestrians each described by 12 describers (PSI's annotators: 9-16) with
// texts that hold, 12 vehicles whose track ids change every second, the default 32-dimension
// text embedding fitted on the scene's phrases; steady state (every window full, every text
// embedded once), so a tick is StreamingExtractor::push() alone.
//   curbside-bench-streaming --benchmark_min_time=1       (main() from benchmark::benchmark_main)
// Counters: per_ped_tick = wall time of one push() / N (the ≤ 5 µs budget of issue 24);
// windows/s = windows written per second.
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "curbside/data/streaming_extractor.hpp"

namespace {

using namespace curbside::data;

const std::vector<std::string>& phrases() {
  static const std::vector<std::string> p = {"The pedestrian hasn't noticed the car.",
                                             "He is looking at my car and steps back.",
                                             "She is waiting at the crosswalk.",
                                             "He steps off the curb toward the road.",
                                             "She is talking on her phone.",
                                             "He raises a hand to let my vehicle pass.",
                                             "The woman is standing still at the curb.",
                                             "He turns his head and looks left and right.",
                                             "My car slows down as she approaches.",
                                             "The man walks along the sidewalk, not crossing.",
                                             "She hesitates, then starts to cross.",
                                             "He is distracted and does not look at traffic.",
                                             "The pedestrian waits for my car to stop.",
                                             "She is walking toward the zebra crossing.",
                                             "He stopped near the parked cars.",
                                             "The boy runs toward the road without looking."};
  return p;
}

const FeatureExtractor& extractor() {
  static const FeatureExtractor fx = [] {
    FeatureExtractorOptions o;  // 32 dimensions, as the shipped bundle
    o.text.min_df = 1;
    auto r = FeatureExtractor::fit_texts(phrases(), o);
    if (!r.ok()) std::abort();
    return std::move(*r);
  }();
  return fx;
}

// Frames and their storage, built before timing; frame k of the loop replays scene k % size.
struct Scene {
  std::vector<std::vector<RoadUser>> users;
  std::vector<std::vector<ObservedDescription>> descriptions;
  std::vector<ObservedDecision> decisions{{SpeedDecision::decrease, DirectionDecision::straight}};
};

Scene make_scene(int n_peds, int n_frames) {
  Scene s;
  for (int f = 0; f < n_frames; ++f) {
    std::vector<RoadUser> u;
    std::vector<ObservedDescription> d;
    for (int p = 0; p < n_peds; ++p) {
      const float h = 50.0f + static_cast<float>(p % 10) * 9.0f;
      const float cx = 40.0f + 19.0f * static_cast<float>(p) + 0.4f * static_cast<float>(f % 60);
      u.push_back(RoadUser{ObjectType::pedestrian, p, Box{cx - 0.2f * h, 420 - h, cx + 0.2f * h, 420}});
      for (uint32_t a = 0; a < 12; ++a) {
        ObservedDescription o;
        o.track_id = p;
        o.describer_id = a;
        o.text = phrases()[(static_cast<size_t>(p) * 3 + a) % phrases().size()];
        d.push_back(o);
      }
    }
    for (int v = 0; v < 12; ++v) {
      const int32_t id = 1000 + 100 * (f / 30) + v;
      u.push_back(RoadUser{ObjectType::car, id, Box{50.0f + 100 * v, 380, 130.0f + 100 * v, 440}});
    }
    s.users.push_back(std::move(u));
    s.descriptions.push_back(std::move(d));
  }
  return s;
}

void BM_StreamingPush(benchmark::State& state) {
  const int n_peds = static_cast<int>(state.range(0));
  const FeatureExtractor& fx = extractor();
  constexpr int kFrames = 600;  // car ids repeat after 20 s, long after their tracks were evicted
  const Scene scene = make_scene(n_peds, kFrames);
  auto sx = StreamingExtractor::create(fx, {});
  if (!sx.ok()) {
    state.SkipWithError(sx.status().to_string().c_str());
    return;
  }
  StreamingBatch out(fx.schema());
  int64_t f = 0;
  auto push = [&]() {
    const size_t k = static_cast<size_t>(f % kFrames);
    ObservationFrame o;
    o.stamp_ns = f * 33'333'333 + 1;
    o.frame_index = f;
    o.ego_speed_kmh = 30.0f - 0.01f * static_cast<float>(f % 500);
    o.decisions = scene.decisions.data();
    o.n_decisions = static_cast<int>(scene.decisions.size());
    o.road_users = scene.users[k].data();
    o.n_road_users = static_cast<int>(scene.users[k].size());
    o.descriptions = scene.descriptions[k].data();
    o.n_descriptions = static_cast<int>(scene.descriptions[k].size());
    ++f;
    return sx->push(o, out);
  };
  for (int i = 0; i < kFrames; ++i) {  // warm-up: windows full, texts embedded, slots used
    if (!push().ok()) {
      state.SkipWithError("warm-up push failed");
      return;
    }
  }
  int64_t windows = 0;
  for (auto _ : state) {
    const curbside::Status s = push();
    benchmark::DoNotOptimize(out.size());
    if (!s.ok()) {
      state.SkipWithError(s.to_string().c_str());
      break;
    }
    windows += out.size();
  }
  state.counters["per_ped_tick"] = benchmark::Counter(static_cast<double>(state.iterations()) * n_peds,
                                                      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["windows/s"] = benchmark::Counter(static_cast<double>(windows), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StreamingPush)->ArgName("pedestrians")->Arg(1)->Arg(8)->Arg(32)->Arg(64)->UseRealTime();

}  // namespace
