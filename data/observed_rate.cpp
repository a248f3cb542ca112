#include "curbside/data/observed_rate.hpp"

#include <algorithm>
#include <map>
#include <string>
#include <tuple>
#include <vector>

#include "curbside/data/psi_observation_stream.hpp"
#include "curbside/data/streaming_extractor.hpp"

namespace curbside::data {
namespace {

using Key = std::tuple<std::string, int, int>;  // video, track id, label frame

// "track_13" or "track_13-0" (a baseline segment name) -> 13.
int track_id_of(const std::string& segment) {
  const size_t b = segment.find('_');
  return b == std::string::npos ? -1 : std::atoi(segment.c_str() + b + 1);
}

template <typename T>
void keep_rows(std::vector<T>& v, const std::vector<char>& keep, size_t width) {
  if (v.empty()) return;
  size_t out = 0;
  for (size_t r = 0; r < keep.size(); ++r) {
    if (!keep[r]) continue;
    if (out != r) std::copy(v.begin() + r * width, v.begin() + (r + 1) * width, v.begin() + out * width);
    ++out;
  }
  v.resize(out * width);
}

Status observe_split(const PsiDataset& ds, const FeatureExtractor& fx, int step, bool keep_full_rate_features,
                     const FeatureSchema& schema, FeatureSplit& split, ObservedRateCounts& counts) {
  const size_t na = static_cast<size_t>(schema.dim(Stream::attention)),
               np = static_cast<size_t>(schema.dim(Stream::positional)),
               ns = static_cast<size_t>(schema.dim(Stream::situational));
  std::map<Key, size_t> row_of;
  for (size_t r = 0; r < split.keys.size(); ++r) {
    const SampleKey& k = split.keys[r];
    row_of[{k.video, track_id_of(k.track), k.frame}] = r;
  }
  std::vector<char> keep(split.keys.size(), 0);
  StreamingBatch out(fx.schema());
  for (const PsiVideo& video : ds.videos) {
    if (split.name != to_string(video.split)) continue;
    PsiObservationStream stream(video);
    for (int phase = 0; phase < step; ++phase) {
      auto sx = StreamingExtractor::create(fx, {});
      if (!sx) return sx.status();
      for (int f = phase; f < stream.num_frames(); f += step) {
        if (Status s = sx->push(stream.frame(f), out); !s.ok())
          return Status(s.code(), video.name + " frame " + std::to_string(f) + ": " + s.message());
        for (int i = 0; i < out.size(); ++i) {
          const StreamingWindow& w = out.window(i);
          const auto it = row_of.find({video.name, w.track_id, static_cast<int>(w.frame_index) + 1});
          if (it == row_of.end()) continue;  // no label frame offline
          const size_t r = it->second;
          keep[r] = 1;
          if (keep_full_rate_features) continue;
          std::copy(out.attention(i), out.attention(i) + na, split.attention.begin() + r * na);
          std::copy(out.positional(i), out.positional(i) + np, split.positional.begin() + r * np);
          std::copy(out.situational(i), out.situational(i) + ns, split.situational.begin() + r * ns);
        }
      }
    }
  }
  counts.windows += static_cast<int64_t>(keep.size());
  keep_rows(split.attention, keep, na);
  keep_rows(split.positional, keep, np);
  keep_rows(split.situational, keep, ns);
  keep_rows(split.label, keep, 1);
  keep_rows(split.soft_label, keep, 1);
  keep_rows(split.disagreement, keep, 1);
  keep_rows(split.bayes_posterior, keep, 1);
  keep_rows(split.shifted, keep, 1);
  keep_rows(split.bystander, keep, 1);
  keep_rows(split.keys, keep, 1);
  split.n = static_cast<int64_t>(split.keys.size());
  counts.reproduced += split.n;
  return Status{};
}

}  // namespace

Result<ObservedRateCounts> observe_at_rate(const PsiDataset& ds, const FeatureExtractor& fx, int rate_hz,
                                           bool keep_full_rate_features, FeatureDataset& fd) {
  if (rate_hz != 10 && rate_hz != 15 && rate_hz != 30)
    return invalid_argument("observed rate: " + std::to_string(rate_hz) +
                            " Hz; 10, 15 or 30 (30 / rate frames per observation on the 30 fps grid)");
  const int step = 30 / rate_hz;
  ObservedRateCounts counts;
  for (FeatureSplit& split : fd.splits) {
    if (Status s = observe_split(ds, fx, step, keep_full_rate_features, fd.schema, split, counts); !s.ok()) return s;
  }
  return counts;
}

}  // namespace curbside::data
