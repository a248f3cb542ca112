#include "curbside/train/weight_average.hpp"

#include <filesystem>
#include <stdexcept>

#include <gtest/gtest.h>

namespace curbside::train {
namespace {

namespace fs = std::filesystem;

std::string temp_file(const std::string& name) {
  const fs::path dir = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "weight_average";
  fs::create_directories(dir);
  const fs::path p = dir / name;
  fs::remove(p);
  return p.string();
}

// The average follows avg = d * avg + (1 - d) * param with d = min(decay, (1 + step) / (10 + step)).
TEST(WeightAverage, AveragesWithTheWarmUpDecayAndSwapsBackAndForth) {
  torch::Tensor w = torch::zeros({2});
  WeightAverage avg({w}, 0.99);
  w.fill_(10.0f);
  avg.update(0);  // d = min(0.99, 1/10) = 0.1: avg = 0.1 * 0 + 0.9 * 10 = 9
  avg.swap();
  EXPECT_FLOAT_EQ(w[0].item<float>(), 9.0f);
  avg.swap();
  EXPECT_FLOAT_EQ(w[1].item<float>(), 10.0f);
  avg.update(1000);  // d = min(0.99, 1001/1010) = 0.99: avg = 0.99 * 9 + 0.01 * 10 = 9.01
  avg.swap();
  EXPECT_NEAR(w[0].item<float>(), 9.01f, 1e-5);
}

TEST(WeightAverage, LoadRestoresWhatWasSavedAndRefusesAnotherModelsFile) {
  torch::Tensor a = torch::full({3}, 2.0f), b = torch::full({2, 2}, 4.0f);
  WeightAverage saved({a, b}, 0.5);
  const std::string path = temp_file("two.pt");
  saved.save(path);

  torch::Tensor a2 = torch::zeros({3}), b2 = torch::zeros({2, 2});
  WeightAverage loaded({a2, b2}, 0.5);
  loaded.load(path);
  loaded.swap();
  EXPECT_TRUE(torch::equal(a2, a));
  EXPECT_TRUE(torch::equal(b2, b));

  // Another tensor count, another shape, no file: each refused, naming the file.
  torch::Tensor only = torch::zeros({3});
  WeightAverage one({only}, 0.5);
  EXPECT_THROW(one.load(path), std::runtime_error);
  torch::Tensor c = torch::zeros({3}), d = torch::zeros({4});
  WeightAverage other_shape({c, d}, 0.5);
  try {
    other_shape.load(path);
    FAIL() << "a tensor of another shape was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("tensor 1 has another shape"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
  EXPECT_ANY_THROW(loaded.load(temp_file("missing.pt")));
}

}  // namespace
}  // namespace curbside::train
