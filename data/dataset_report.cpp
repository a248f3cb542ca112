#include "curbside/data/dataset_report.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <set>

namespace curbside::data {
namespace {

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

SplitStats compute_split_stats(const FeatureSchema& schema, const FeatureSplit& split) {
  SplitStats s;
  s.name = split.name;
  s.n = split.n;
  double soft = 0, dis = 0;
  for (int64_t i = 0; i < split.n; ++i) {
    s.positives += split.label[i] >= 0.5f ? 1 : 0;
    soft += split.soft_label[i];
    dis += split.disagreement[i];
    if (!split.shifted.empty()) s.shifted += split.shifted[i] != 0 ? 1 : 0;
  }
  if (split.n > 0) {
    s.soft_label_mean = soft / static_cast<double>(split.n);
    s.disagreement_mean = dis / static_cast<double>(split.n);
  }
  s.has_bayes_posterior = !split.bayes_posterior.empty();
  for (int st = 0; st < kNumRawStreams; ++st) {
    const auto stream = static_cast<Stream>(st);
    const int dim = schema.dim(stream);
    const std::vector<float>& x = split.stream(stream);
    for (int j = 0; j < dim; ++j) {
      FeatureStats f;
      f.name = schema.feature(stream, j).name;
      f.stream = stream;
      double sum = 0, sum2 = 0;
      int64_t finite = 0, zeros = 0;
      f.min = std::numeric_limits<double>::infinity();
      f.max = -std::numeric_limits<double>::infinity();
      for (int64_t i = 0; i < split.n; ++i) {
        const double v = x[static_cast<size_t>(i) * dim + j];
        if (!std::isfinite(v)) {
          ++f.non_finite;
          continue;
        }
        ++finite;
        sum += v;
        sum2 += v * v;
        zeros += v == 0 ? 1 : 0;
        f.min = std::min(f.min, v);
        f.max = std::max(f.max, v);
      }
      if (finite > 0) {
        f.mean = sum / static_cast<double>(finite);
        f.stddev = std::sqrt(std::max(0.0, sum2 / static_cast<double>(finite) - f.mean * f.mean));
        f.zero_fraction = static_cast<double>(zeros) / static_cast<double>(split.n);
      } else {
        f.min = f.max = 0;
      }
      s.features.push_back(f);
    }
  }
  return s;
}

std::string format_dataset_report(const FeatureDataset& ds) {
  std::string out;
  char hash[24];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(ds.schema.hash()));
  out += "schema " + ds.schema.version() + " hash " + hash + ": attention " +
         std::to_string(ds.schema.dim(Stream::attention)) + ", positional " +
         std::to_string(ds.schema.dim(Stream::positional)) + ", situational " +
         std::to_string(ds.schema.dim(Stream::situational)) + ", interaction " +
         std::to_string(ds.schema.dim(Stream::interaction)) + " features\n";
  for (const FeatureSplit& split : ds.splits) {
    const SplitStats s = compute_split_stats(ds.schema, split);
    const double pos = s.n > 0 ? static_cast<double>(s.positives) / static_cast<double>(s.n) : 0.0;
    out += "\nsplit " + s.name + ": " + std::to_string(s.n) + " samples, " + std::to_string(s.positives) + " cross (" +
           fmt("%.1f", 100 * pos) + " %), " + std::to_string(s.n - s.positives) + " not cross; mean soft label " +
           fmt("%.4f", s.soft_label_mean) + ", mean disagreement " + fmt("%.4f", s.disagreement_mean);
    if (!split.shifted.empty()) out += ", shifted " + std::to_string(s.shifted);
    out += s.has_bayes_posterior ? ", Bayes posterior present\n" : "\n";
    char line[256];
    std::snprintf(line, sizeof line, "  %-4s %-36s %12s %12s %12s %12s %7s %s\n", "str", "feature", "mean", "std",
                  "min", "max", "zero%", "non-finite");
    out += line;
    for (const FeatureStats& f : s.features) {
      std::snprintf(line, sizeof line, "  %-4s %-36s %12.5g %12.5g %12.5g %12.5g %7.1f %lld\n", short_name(f.stream),
                    f.name.c_str(), f.mean, f.stddev, f.min, f.max, 100 * f.zero_fraction,
                    static_cast<long long>(f.non_finite));
      out += line;
    }
  }
  return out;
}

std::string format_psi_report(const PsiDataset& ds) {
  struct Row {
    int64_t videos = 0, segments = 0, samples = 0, positives = 0, half = 0;
  };
  std::map<int, Row> rows;
  for (const PsiVideo& v : ds.videos) {
    Row& r = rows[static_cast<int>(v.split)];
    ++r.videos;
    r.segments += static_cast<int64_t>(v.segments.size());
  }
  for (const SampleWindow& w : ds.windows) {
    Row& r = rows[static_cast<int>(w.split)];
    ++r.samples;
    r.positives += w.label;
    r.half += w.soft_label == 0.5f ? 1 : 0;
  }
  std::string out;
  for (const auto& [split, r] : rows) {
    const double pos = r.samples > 0 ? static_cast<double>(r.positives) / static_cast<double>(r.samples) : 0.0;
    out += std::string(to_string(static_cast<Split>(split))) + ": " + std::to_string(r.videos) + " videos, " +
           std::to_string(r.segments) + " segments, " + std::to_string(r.samples) + " samples, " +
           std::to_string(r.positives) + " cross (" + fmt("%.1f", 100 * pos) + " %), " + std::to_string(r.half) +
           " with soft label 0.5\n";
  }
  out += "skipped: " + std::to_string(ds.skipped.size()) + " video(s)\n";
  for (const SkippedVideo& s : ds.skipped) out += "  " + s.video + ": " + s.reason + "\n";
  return out;
}

IntentTable ground_truth_table(const PsiDataset& ds, Split split) {
  IntentTable t;
  for (const SampleWindow& w : ds.windows) {
    if (w.split != split) continue;
    const PsiVideo& v = ds.videos[w.video];
    const PedestrianSegment& s = v.segments[w.segment];
    const int pos = w.start + kObservedFrames;
    // In double, as process_sequence.py computes them (the float copies would print 0.6666666865).
    double sum = 0;
    for (const AnnotatorLabels& a : s.annotators) sum += intent_vote(a.intent[pos]);
    const double n = static_cast<double>(s.annotators.size());
    const double prob = n > 0 ? sum / n : 0.0;
    const int label = prob >= 0.5 ? 1 : 0;
    double disagree = 0;
    for (const AnnotatorLabels& a : s.annotators) disagree += intent_vote(a.intent[pos]) != label ? 1 : 0;
    t[v.name][s.name][std::to_string(w.label_frame)] = IntentRecord{double(label), prob, n > 0 ? disagree / n : 0.0};
  }
  return t;
}

}  // namespace curbside::data
