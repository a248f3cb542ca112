// The synthetic `tiny` PSI tree for the client unit tests, written once per test program under
// the build tree, read once.
//   const data::PsiDataset& ds = tiny_dataset();
// Thread safety: call from the test thread.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "data/psi_reader.hpp"
#include "data/synth/synth_tree.hpp"

namespace curbside::client::testing {

inline const std::string& tiny_tree_dir() {
  static const std::string dir = [] {
    const std::string d = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/clients_tiny_tree";
    if (!std::filesystem::exists(d + "/synthetic_truth.json")) {
      data::synth::SynthConfig cfg;
      cfg.preset = "tiny";
      cfg.seed = 7;
      cfg.shared_dir = CURBSIDE_SHARED_DIR;
      auto s = data::synth::write_synthetic_tree(cfg, d);
      EXPECT_TRUE(s.ok()) << s.status().to_string();
    }
    return d;
  }();
  return dir;
}

inline const data::PsiDataset& tiny_dataset() {
  static const data::PsiDataset ds = [] {
    auto r = data::read_psi_tree(tiny_tree_dir());
    EXPECT_TRUE(r.ok()) << r.status().to_string();
    return r.ok() ? std::move(*r) : data::PsiDataset{};
  }();
  return ds;
}

}  // namespace curbside::client::testing
