// The synthetic `tiny` PSI tree for the client unit tests, written once under the build tree and
// read once per test process.
//   const data::PsiDataset& ds = tiny_dataset();
// ctest runs every test in its own process, several at a time: a process writes the tree into a
// directory of its own and renames it into place, so no process ever reads a half-written tree.
// Thread safety: call from the test thread.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include "curbside/data/psi_reader.hpp"
#include "curbside/synth/synth_tree.hpp"

namespace curbside::client::testing {

inline const std::string& tiny_tree_dir() {
  static const std::string dir = [] {
    const std::string d = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/clients_tiny_tree";
    if (!std::filesystem::exists(d)) {
      const std::string mine = d + ".part." + std::to_string(::getpid());
      data::synth::SynthConfig cfg;
      cfg.preset = "tiny";
      cfg.seed = 7;
      cfg.shared_dir = CURBSIDE_SHARED_DIR;
      auto s = data::synth::write_synthetic_tree(cfg, mine);
      EXPECT_TRUE(s.ok()) << s.status().to_string();
      std::error_code ec;
      std::filesystem::rename(mine, d, ec);  // fails if another process got there first: use theirs
      std::filesystem::remove_all(mine, ec);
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
