// Text embedding of annotator descriptions: TF-IDF over word 1..n-grams fitted on the training
// split only, reduced by truncated SVD (LSA) to `dims` components. The fitted state
// (vocabulary, idf, components) serialises to JSON and is all a serving-side client needs to
// compute identical embeddings.
//   auto emb = TextEmbedding::fit(train_texts, {});          // Result<TextEmbedding>
//   std::vector<float> e(emb->dims());  emb->embed("The pedestrian steps back.", e.data());
//   auto again = TextEmbedding::from_json(emb->to_json());   // same numbers, bit for bit
// Thread safety: immutable after fit/from_json; share const.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "curbside/base/status.hpp"

namespace curbside::data {

struct TextEmbeddingOptions {
  int dims = 32;              // LSA components
  int max_ngram = 2;          // word n-grams 1..max_ngram, never across . ; , ! ?
  int min_df = 2;             // a term must occur in at least this many training documents
  int max_vocabulary = 4000;  // keep the most frequent terms (by document frequency)
  int power_iterations = 6;   // subspace iterations of the randomized SVD
  uint64_t seed = 1;          // start basis of the subspace iteration
};

// Sparse term counts: (vocabulary index, count), sorted by index.
using TermCounts = std::vector<std::pair<int, float>>;

class TextEmbedding {
 public:
  TextEmbedding() = default;
  // Fails if no term reaches min_df or dims < 1.
  static Result<TextEmbedding> fit(const std::vector<std::string>& documents, const TextEmbeddingOptions& options);
  static Result<TextEmbedding> from_json(const nlohmann::json& state);
  nlohmann::json to_json() const;

  int dims() const noexcept { return dims_; }
  int max_ngram() const noexcept { return max_ngram_; }
  const std::vector<std::string>& vocabulary() const noexcept { return vocabulary_; }
  const std::vector<float>& idf() const noexcept { return idf_; }
  // Component c's weight of term v: components()[c * vocabulary().size() + v].
  const std::vector<float>& components() const noexcept { return components_; }

  // Adds the in-vocabulary term counts of `text` to `counts` (kept sorted by index).
  void add_counts(const std::string& text, TermCounts& counts) const;
  // Writes dims() values: components · normalise(counts ⊙ idf). All zeros for empty counts.
  void embed_counts(const TermCounts& counts, float* out) const;
  void embed(const std::string& text, float* out) const;
  // The l2-normalised tf-idf vector of counts (sparse, sorted), for tests.
  TermCounts tfidf(const TermCounts& counts) const;

 private:
  int dims_ = 0;
  int max_ngram_ = 2;
  std::vector<std::string> vocabulary_;  // sorted
  std::vector<float> idf_;
  std::vector<float> components_;  // dims_ × |vocabulary|
};

// The n-gram terms of a text, in order (lower-case words joined by single spaces).
std::vector<std::string> text_terms(const std::string& text, int max_ngram);

}  // namespace curbside::data
