#include "curbside/data/text_embedding.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <nlohmann/json.hpp>

namespace curbside::data {

std::vector<std::string> text_terms(const std::string& text, int max_ngram) {
  std::vector<std::string> terms;
  std::vector<std::string> clause;
  auto flush_clause = [&]() {
    for (size_t i = 0; i < clause.size(); ++i) {
      std::string t = clause[i];
      terms.push_back(t);
      for (int n = 2; n <= max_ngram && i + static_cast<size_t>(n) <= clause.size(); ++n) {
        t += " " + clause[i + static_cast<size_t>(n) - 1];
        terms.push_back(t);
      }
    }
    clause.clear();
  };
  std::string cur;
  for (char ch : text) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (std::isalnum(c) || ch == '\'') {
      cur.push_back(static_cast<char>(std::tolower(c)));
      continue;
    }
    if (!cur.empty()) clause.push_back(cur);
    cur.clear();
    if (ch == '.' || ch == ';' || ch == ',' || ch == '!' || ch == '?') flush_clause();
  }
  if (!cur.empty()) clause.push_back(cur);
  flush_clause();
  return terms;
}

Result<TextEmbedding> TextEmbedding::fit(const std::vector<std::string>& docs, const TextEmbeddingOptions& opt) {
  if (opt.dims < 1) return invalid_argument("text embedding: dims must be >= 1, got " + std::to_string(opt.dims));
  if (opt.max_ngram < 1) return invalid_argument("text embedding: max_ngram must be >= 1");
  // Document frequencies.
  std::map<std::string, int> df;
  std::vector<std::vector<std::string>> doc_terms(docs.size());
  for (size_t d = 0; d < docs.size(); ++d) {
    doc_terms[d] = text_terms(docs[d], opt.max_ngram);
    std::vector<std::string> uniq = doc_terms[d];
    std::sort(uniq.begin(), uniq.end());
    uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
    for (const auto& t : uniq) ++df[t];
  }
  std::vector<std::pair<std::string, int>> kept;
  for (const auto& [t, n] : df) {
    if (n >= opt.min_df) kept.emplace_back(t, n);
  }
  if (kept.empty())
    return invalid_argument("text embedding: no term occurs in min_df=" + std::to_string(opt.min_df) +
                            " training documents");
  std::stable_sort(kept.begin(), kept.end(), [](const auto& a, const auto& b) { return a.second > b.second; });
  if (static_cast<int>(kept.size()) > opt.max_vocabulary) kept.resize(static_cast<size_t>(opt.max_vocabulary));
  std::sort(kept.begin(), kept.end());

  TextEmbedding e;
  e.max_ngram_ = opt.max_ngram;
  const double n_docs = static_cast<double>(docs.size());
  for (const auto& [t, n] : kept) {
    e.vocabulary_.push_back(t);
    // Smooth idf, as scikit-learn's TfidfVectorizer: ln((1 + n) / (1 + df)) + 1.
    e.idf_.push_back(static_cast<float>(std::log((1.0 + n_docs) / (1.0 + n)) + 1.0));
  }
  const int V = static_cast<int>(e.vocabulary_.size());
  const int k = std::min(opt.dims, V);
  e.dims_ = opt.dims;

  // X: documents × terms, rows l2-normalised tf-idf (float state, as used at inference).
  std::vector<Eigen::Triplet<double>> trip;
  for (size_t d = 0; d < docs.size(); ++d) {
    TermCounts counts;
    e.add_counts(docs[d], counts);
    for (const auto& [v, x] : e.tfidf(counts)) trip.emplace_back(static_cast<int>(d), v, x);
  }
  Eigen::SparseMatrix<double> X(static_cast<int>(docs.size()), V);
  X.setFromTriplets(trip.begin(), trip.end());

  // Randomized subspace iteration (Halko et al. 2011) for the top right singular vectors.
  const int l = std::min(V, k + 10);
  Eigen::MatrixXd Q(V, l);
  uint64_t s = opt.seed * 0x9E3779B97F4A7C15ULL + 1;
  for (int j = 0; j < l; ++j) {
    for (int i = 0; i < V; ++i) {
      s ^= s << 13;
      s ^= s >> 7;
      s ^= s << 17;
      Q(i, j) = static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5;
    }
  }
  auto orthonormalise = [](Eigen::MatrixXd& M) {
    Eigen::HouseholderQR<Eigen::MatrixXd> qr(M);
    M = qr.householderQ() * Eigen::MatrixXd::Identity(M.rows(), M.cols());
  };
  orthonormalise(Q);
  for (int it = 0; it < opt.power_iterations; ++it) {
    Eigen::MatrixXd Y = X.transpose() * (X * Q);
    orthonormalise(Y);
    Q = Y;
  }
  const Eigen::MatrixXd B = X * Q;  // n × l
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(B.transpose() * B);
  // Eigenvalues ascending: take the last k, largest first.
  e.components_.assign(static_cast<size_t>(e.dims_) * static_cast<size_t>(V), 0.0f);
  for (int c = 0; c < k; ++c) {
    Eigen::VectorXd comp = Q * eig.eigenvectors().col(l - 1 - c);
    // Sign convention: the largest-magnitude weight is positive (deterministic output).
    Eigen::Index arg = 0;
    comp.cwiseAbs().maxCoeff(&arg);
    if (comp(arg) < 0) comp = -comp;
    for (int v = 0; v < V; ++v)
      e.components_[static_cast<size_t>(c) * static_cast<size_t>(V) + static_cast<size_t>(v)] =
          static_cast<float>(comp(v));
  }
  // Components beyond the vocabulary size (tiny corpora) stay zero.
  return e;
}

void TextEmbedding::add_counts(const std::string& text, TermCounts& counts) const {
  std::map<int, float> acc(counts.begin(), counts.end());
  for (const auto& t : text_terms(text, max_ngram_)) {
    auto it = std::lower_bound(vocabulary_.begin(), vocabulary_.end(), t);
    if (it != vocabulary_.end() && *it == t) acc[static_cast<int>(it - vocabulary_.begin())] += 1.0f;
  }
  counts.assign(acc.begin(), acc.end());
}

TermCounts TextEmbedding::tfidf(const TermCounts& counts) const {
  TermCounts out;
  double norm = 0;
  for (const auto& [v, c] : counts) {
    const double x = static_cast<double>(c) * idf_[static_cast<size_t>(v)];
    norm += x * x;
  }
  if (norm <= 0) return out;
  norm = std::sqrt(norm);
  for (const auto& [v, c] : counts)
    out.emplace_back(v, static_cast<float>(static_cast<double>(c) * idf_[static_cast<size_t>(v)] / norm));
  return out;
}

void TextEmbedding::embed_counts(const TermCounts& counts, float* out) const {
  const size_t V = vocabulary_.size();
  for (int c = 0; c < dims_; ++c) out[c] = 0.0f;
  const TermCounts x = tfidf(counts);
  for (int c = 0; c < dims_; ++c) {
    double acc = 0;
    for (const auto& [v, w] : x)
      acc += static_cast<double>(w) * components_[static_cast<size_t>(c) * V + static_cast<size_t>(v)];
    out[c] = static_cast<float>(acc);
  }
}

void TextEmbedding::embed(const std::string& text, float* out) const {
  TermCounts counts;
  add_counts(text, counts);
  embed_counts(counts, out);
}

nlohmann::json TextEmbedding::to_json() const {
  nlohmann::json j;
  j["type"] = "tfidf-lsa";
  j["version"] = 1;
  j["max_ngram"] = max_ngram_;
  j["dims"] = dims_;
  j["vocabulary"] = vocabulary_;
  j["idf"] = idf_;
  auto& comps = j["components"] = nlohmann::json::array();
  const size_t V = vocabulary_.size();
  for (int c = 0; c < dims_; ++c) {
    comps.push_back(std::vector<float>(components_.begin() + static_cast<long>(static_cast<size_t>(c) * V),
                                       components_.begin() + static_cast<long>(static_cast<size_t>(c + 1) * V)));
  }
  return j;
}

Result<TextEmbedding> TextEmbedding::from_json(const nlohmann::json& j) {
  const std::string w = "extractor_state.text_embedding";
  try {
    if (!j.is_object()) return invalid_argument(w + " must be an object");
    if (j.value("type", std::string()) != "tfidf-lsa") return invalid_argument(w + ".type must be 'tfidf-lsa'");
    TextEmbedding e;
    e.max_ngram_ = j.at("max_ngram").get<int>();
    e.dims_ = j.at("dims").get<int>();
    e.vocabulary_ = j.at("vocabulary").get<std::vector<std::string>>();
    e.idf_ = j.at("idf").get<std::vector<float>>();
    if (e.dims_ < 1) return invalid_argument(w + ".dims must be >= 1");
    if (e.idf_.size() != e.vocabulary_.size())
      return invalid_argument(w + ".idf has " + std::to_string(e.idf_.size()) + " values for " +
                              std::to_string(e.vocabulary_.size()) + " terms");
    if (!std::is_sorted(e.vocabulary_.begin(), e.vocabulary_.end()))
      return invalid_argument(w + ".vocabulary must be sorted");
    const auto& comps = j.at("components");
    if (!comps.is_array() || static_cast<int>(comps.size()) != e.dims_)
      return invalid_argument(w + ".components must have dims rows");
    for (size_t c = 0; c < comps.size(); ++c) {
      auto row = comps[c].get<std::vector<float>>();
      if (row.size() != e.vocabulary_.size())
        return invalid_argument(w + ".components[" + std::to_string(c) + "] has the wrong length");
      e.components_.insert(e.components_.end(), row.begin(), row.end());
    }
    return e;
  } catch (const nlohmann::json::exception& ex) {
    return invalid_argument(w + ": " + ex.what());
  }
}

}  // namespace curbside::data
