#include "curbside/research/label_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include <nlohmann/json.hpp>

#include "curbside/data/json_file.hpp"

namespace curbside::data::synth {
LabelStatistics compute_label_statistics(const LabelTable& table) {
  LabelStatistics s;
  std::vector<int> lengths;
  for (const auto& [video, segs] : table) {
    s.videos += 1;
    s.max_segments_per_video = std::max(s.max_segments_per_video, static_cast<int>(segs.size()));
    for (const auto& [seg, frames] : segs) {
      s.segments += 1;
      lengths.push_back(static_cast<int>(frames.size()));
      int prev = -1, changes = 0;
      for (const auto& [f, x] : frames) {
        s.samples += 1;
        s.positives += x.first;
        if (prev >= 0 && x.first != prev) ++changes;
        prev = x.first;
        if (x.second == 0.5) s.soft_label_half += 1;
        const int bin = std::clamp(static_cast<int>(std::lround(x.second * 10)), 0, 10);
        s.soft_histogram[static_cast<size_t>(bin)] += 1;
      }
      s.label_changes += changes;
      s.segments_with_change += changes > 0;
    }
  }
  if (!lengths.empty()) {
    std::sort(lengths.begin(), lengths.end());
    s.min_samples_per_segment = lengths.front();
    s.max_samples_per_segment = lengths.back();
    s.median_samples_per_segment = lengths.size() % 2
                                       ? lengths[lengths.size() / 2]
                                       : 0.5 * (lengths[lengths.size() / 2 - 1] + lengths[lengths.size() / 2]);
    s.mean_samples_per_segment = static_cast<double>(s.samples) / static_cast<double>(s.segments);
  }
  return s;
}

Result<LabelStatistics> statistics_of_gt_file(const std::string& path) {
  auto j = read_json_file(path);
  if (!j) return j.status();
  LabelTable t;
  try {
    for (const auto& [video, tracks] : j->items()) {
      for (const auto& [track, frames] : tracks.items()) {
        for (const auto& [frame, x] : frames.items()) {
          t[video][track][std::stoi(frame)] = {x.at("intent").get<int>(), x.at("intent_prob").get<double>()};
        }
      }
    }
  } catch (const std::exception& e) {
    return invalid_argument(path + ": expected video -> track -> frame -> {intent, intent_prob} (" + e.what() + ")");
  }
  return compute_label_statistics(t);
}

Result<LabelStatistics> statistics_of_sidecar(const std::string& path, const std::string& split) {
  auto j = read_json_file(path);
  if (!j) return j.status();
  LabelTable t;
  try {
    for (const auto& [video, v] : j->at("videos").items()) {
      if (v.at("split").get<std::string>() != split) continue;
      if (v.at("shifted").get<bool>()) continue;  // a deliberate change of the model, not calibrated
      for (const auto& [seg, frames] : v.at("samples").items()) {
        for (const auto& [frame, x] : frames.items()) {
          t[video][seg][std::stoi(frame)] = {x.at("label").get<int>(), x.at("soft_label").get<double>()};
        }
      }
    }
  } catch (const std::exception& e) {
    return invalid_argument(
        path + ": expected videos.<video>.{split, shifted, samples.<segment>.<frame>.{label, soft_label}} (" +
        e.what() + ")");
  }
  return compute_label_statistics(t);
}

std::string format_side_by_side(const LabelStatistics& r, const LabelStatistics& s) {
  std::string out;
  char buf[256];
  auto row = [&](const char* name, double a, double b, const char* fmt) {
    char fa[64], fb[64];
    std::snprintf(fa, sizeof fa, fmt, a);
    std::snprintf(fb, sizeof fb, fmt, b);
    std::snprintf(buf, sizeof buf, "| %-38s | %12s | %12s |\n", name, fa, fb);
    out += buf;
  };
  auto pct = [](int a, int n) { return n ? 100.0 * a / n : 0.0; };
  out += "| statistic                              |         real |    synthetic |\n";
  out += "|----------------------------------------|-------------:|-------------:|\n";
  row("videos", r.videos, s.videos, "%.0f");
  row("segments", r.segments, s.segments, "%.0f");
  row("samples", r.samples, s.samples, "%.0f");
  row("segments per video (mean)", r.videos ? 1.0 * r.segments / r.videos : 0,
      s.videos ? 1.0 * s.segments / s.videos : 0, "%.2f");
  row("segments per video (max)", r.max_segments_per_video, s.max_segments_per_video, "%.0f");
  row("samples per segment (mean)", r.mean_samples_per_segment, s.mean_samples_per_segment, "%.1f");
  row("samples per segment (median)", r.median_samples_per_segment, s.median_samples_per_segment, "%.1f");
  row("samples per segment (min)", r.min_samples_per_segment, s.min_samples_per_segment, "%.0f");
  row("samples per segment (max)", r.max_samples_per_segment, s.max_samples_per_segment, "%.0f");
  row("label = 1 (cross), %", pct(r.positives, r.samples), pct(s.positives, s.samples), "%.1f");
  row("label changes within segments", r.label_changes, s.label_changes, "%.0f");
  row("label changes per 1000 samples", r.samples ? 1000.0 * r.label_changes / r.samples : 0,
      s.samples ? 1000.0 * s.label_changes / s.samples : 0, "%.2f");
  row("segments with a label change, %", pct(r.segments_with_change, r.segments),
      pct(s.segments_with_change, s.segments), "%.1f");
  row("soft label exactly 0.5, %", pct(r.soft_label_half, r.samples), pct(s.soft_label_half, s.samples), "%.1f");
  for (int b = 0; b <= 10; ++b) {
    char name[64];
    std::snprintf(name, sizeof name, "soft label ~ %.1f, %%", b / 10.0);
    row(name, pct(r.soft_histogram[static_cast<size_t>(b)], r.samples),
        pct(s.soft_histogram[static_cast<size_t>(b)], s.samples), "%.1f");
  }
  return out;
}

}  // namespace curbside::data::synth
