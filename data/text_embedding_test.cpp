#include "curbside/data/text_embedding.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

namespace curbside::data {
namespace {

TEST(TextTerms, UnigramsAndBigramsWithinClauses) {
  const auto t = text_terms("He steps back. Crosswalk", 2);
  const std::vector<std::string> expected{"he", "he steps", "steps", "steps back", "back", "crosswalk"};
  EXPECT_EQ(t, expected);
}

TextEmbeddingOptions unigram_options(int dims) {
  TextEmbeddingOptions o;
  o.dims = dims;
  o.max_ngram = 1;
  o.min_df = 1;
  return o;
}

// Corpus {"a b", "a c", "a b b"}: df a=3, b=2, c=1, n=3; smooth idf = ln((1+n)/(1+df)) + 1.
TEST(TextEmbedding, TfIdfMatchesHandComputedValues) {
  auto e = TextEmbedding::fit({"a b", "a c", "a b b"}, unigram_options(2));
  ASSERT_TRUE(e.ok()) << e.status().to_string();
  ASSERT_EQ(e->vocabulary(), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_NEAR(e->idf()[0], 1.0, 1e-6);
  EXPECT_NEAR(e->idf()[1], std::log(4.0 / 3.0) + 1.0, 1e-6);  // 1.287682
  EXPECT_NEAR(e->idf()[2], std::log(2.0) + 1.0, 1e-6);        // 1.693147
  TermCounts counts;
  e->add_counts("a b b z", counts);  // z is out of vocabulary
  ASSERT_EQ(counts.size(), 2u);
  const auto x = e->tfidf(counts);
  // (1 * 1, 2 * 1.287682) / sqrt(1 + 2.575364^2) = (0.361965, 0.932190)
  EXPECT_NEAR(x[0].second, 0.361965, 1e-5);
  EXPECT_NEAR(x[1].second, 0.932190, 1e-5);
}

TEST(TextEmbedding, ComponentsAreTheTopRightSingularVectors) {
  const std::vector<std::string> docs{"a b", "a c", "a b b", "c d", "d d e", "b e", "a e e", "c c d"};
  auto e = TextEmbedding::fit(docs, unigram_options(3));
  ASSERT_TRUE(e.ok());
  const int V = static_cast<int>(e->vocabulary().size());
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(static_cast<int>(docs.size()), V);
  for (size_t d = 0; d < docs.size(); ++d) {
    TermCounts c;
    e->add_counts(docs[d], c);
    for (const auto& [v, w] : e->tfidf(c)) X(static_cast<int>(d), v) = w;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(X, Eigen::ComputeFullV);
  for (int c = 0; c < 3; ++c) {
    Eigen::VectorXd comp(V);
    for (int v = 0; v < V; ++v) comp(v) = e->components()[static_cast<size_t>(c * V + v)];
    EXPECT_NEAR(std::abs(comp.dot(svd.matrixV().col(c))), 1.0, 1e-4) << "component " << c;
  }
  // embed = components · tfidf
  std::vector<float> out(3);
  e->embed("a b b", out.data());
  TermCounts c;
  e->add_counts("a b b", c);
  double expect0 = 0;
  for (const auto& [v, w] : e->tfidf(c)) expect0 += w * e->components()[static_cast<size_t>(v)];
  EXPECT_NEAR(out[0], expect0, 1e-6);
}

TEST(TextEmbedding, JsonRoundTripGivesIdenticalEmbeddings) {
  const std::vector<std::string> docs{"He steps back.", "She is looking at my car.", "He steps off the curb.",
                                      "She is waiting; crosswalk.", "He is looking at the car and steps back."};
  TextEmbeddingOptions o;
  o.dims = 4;
  o.min_df = 1;
  auto e = TextEmbedding::fit(docs, o);
  ASSERT_TRUE(e.ok());
  auto back = TextEmbedding::from_json(nlohmann::json::parse(e->to_json().dump()));
  ASSERT_TRUE(back.ok()) << back.status().to_string();
  for (const auto& d : docs) {
    std::vector<float> a(4), b(4);
    e->embed(d, a.data());
    back->embed(d, b.data());
    EXPECT_EQ(a, b) << d;
  }
}

TEST(TextEmbedding, RejectsACorruptState) {
  auto e = TextEmbedding::fit({"a b", "a c"}, unigram_options(2));
  ASSERT_TRUE(e.ok());
  auto j = e->to_json();
  j["idf"].erase(0);
  auto bad = TextEmbedding::from_json(j);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(bad.status().message().find("idf"), std::string::npos);
  auto empty = TextEmbedding::fit({"a", "b"}, TextEmbeddingOptions{});  // min_df 2: nothing left
  ASSERT_FALSE(empty.ok());
  EXPECT_NE(empty.status().message().find("min_df"), std::string::npos);
}

}  // namespace
}  // namespace curbside::data
