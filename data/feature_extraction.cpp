#include "curbside/data/feature_extraction.hpp"

#include <atomic>
#include <mutex>
#include <thread>

namespace curbside::data {

Result<FeatureSplit> extract_split(const PsiDataset& ds, const FeatureExtractor& fx, Split split,
                                   const SyntheticTruth* truth, int threads,
                                   const std::function<void(size_t, size_t)>& progress) {
  FeatureSplit out;
  out.name = to_string(split);
  std::vector<size_t> idx;
  for (size_t i = 0; i < ds.windows.size(); ++i) {
    if (ds.windows[i].split == split) idx.push_back(i);
  }
  const size_t n = idx.size();
  out.n = static_cast<int64_t>(n);
  const int da = fx.schema().dim(Stream::attention), dp = fx.schema().dim(Stream::positional),
            dsit = fx.schema().dim(Stream::situational);
  out.attention.assign(n * static_cast<size_t>(da), 0.0f);
  out.positional.assign(n * static_cast<size_t>(dp), 0.0f);
  out.situational.assign(n * static_cast<size_t>(dsit), 0.0f);
  out.label.resize(n);
  out.soft_label.resize(n);
  out.disagreement.resize(n);
  out.keys.resize(n);
  const bool roles = truth && truth->has_roles();
  if (truth) {
    out.bayes_posterior.resize(n);
    out.shifted.resize(n);
  }
  if (roles) out.bystander.resize(n);
  // Work unit: one video (its windows are contiguous in ds.windows).
  std::vector<std::pair<size_t, size_t>> ranges;  // [begin, end) into idx
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && ds.windows[idx[j]].video == ds.windows[idx[i]].video) ++j;
    ranges.emplace_back(i, j);
    i = j;
  }
  std::atomic<size_t> next{0}, done{0};
  std::mutex mu;
  Status first_error;
  auto worker = [&]() {
    for (;;) {
      const size_t r = next.fetch_add(1);
      if (r >= ranges.size()) return;
      const auto [b, e] = ranges[r];
      const PsiVideo& video = ds.videos[static_cast<size_t>(ds.windows[idx[b]].video)];
      const FeatureExtractor::VideoCache cache = fx.prepare(video);
      for (size_t k = b; k < e; ++k) {
        const SampleWindow& w = ds.windows[idx[k]];
        const WindowView view(ds, w);
        fx.extract(view, cache, &out.attention[k * static_cast<size_t>(da)],
                   &out.positional[k * static_cast<size_t>(dp)], &out.situational[k * static_cast<size_t>(dsit)]);
        out.label[k] = w.label;
        out.soft_label[k] = w.soft_label;
        out.disagreement[k] = w.disagreement;
        out.keys[k] = SampleKey{video.name, view.segment().name, w.label_frame};
        if (truth) {
          const auto p = truth->p_label(video.name, view.segment().name, w.label_frame);
          const auto shifted = truth->shifted(video.name);
          if (!p.ok() || !shifted.ok()) {
            std::lock_guard<std::mutex> lock(mu);
            if (first_error.ok()) first_error = !p.ok() ? p.status() : shifted.status();
            continue;
          }
          out.bayes_posterior[k] = static_cast<float>(*p);
          out.shifted[k] = *shifted ? 1 : 0;
          if (roles) {
            const auto bystander = truth->bystander(video.name, view.segment().name);
            if (!bystander.ok()) {
              std::lock_guard<std::mutex> lock(mu);
              if (first_error.ok()) first_error = bystander.status();
              continue;
            }
            out.bystander[k] = *bystander ? 1 : 0;
          }
        }
      }
      const size_t d = done.fetch_add(e - b) + (e - b);
      if (progress) {
        std::lock_guard<std::mutex> lock(mu);
        progress(d, n);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < std::max(1, threads); ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (!first_error.ok()) return first_error;
  return out;
}

Result<FeatureDataset> extract_feature_dataset(const PsiDataset& ds, const ExtractionOptions& opt) {
  auto fx = FeatureExtractor::fit(ds, Split::train, opt.extractor);
  if (!fx) return fx.status();
  return extract_feature_dataset(ds, opt, *fx);
}

Result<FeatureDataset> extract_feature_dataset(const PsiDataset& ds, const ExtractionOptions& opt,
                                               const FeatureExtractor& fx) {
  FeatureDataset out;
  out.schema = fx.schema();
  out.extractor_state = fx.state();
  size_t total = 0, base = 0;
  for (const auto& w : ds.windows) total += w.split != Split::none;
  for (Split s : {Split::train, Split::val, Split::test}) {
    auto progress = [&](size_t d, size_t) {
      if (opt.progress) opt.progress(base + d, total);
    };
    auto split = extract_split(ds, fx, s, opt.synthetic_truth, opt.threads, progress);
    if (!split) return split.status();
    base += static_cast<size_t>(split->n);
    if (split->n > 0) out.splits.push_back(std::move(*split));
  }
  return out;
}

}  // namespace curbside::data
