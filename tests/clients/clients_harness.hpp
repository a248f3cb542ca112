// Helpers of the client integration tests: a synthetic tiny tree and a demo bundle made with the
// project's own tools (once per test program, under the build tree), curbsided as a child
// process, and JSON-lines parsing of the planner's output.
//   const auto& f = fixtures();   auto svc = start_service(f.bundle);
// Thread safety: the test thread only.
#pragma once

#include <chrono>
#include <csignal>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/support/child_process.hpp"

namespace curbside::testing {

struct ClientFixtures {
  std::string dir, tree, bundle;
};

inline int run_tool(const std::vector<std::string>& argv, std::string* output = nullptr, int timeout_s = 60) {
  auto c = ChildProcess::spawn(argv);
  if (!c) return -1;
  const int rc = (*c)->wait_for_exit(std::chrono::seconds(timeout_s));
  if (output) *output = (*c)->output();
  return rc;
}

inline const ClientFixtures& fixtures() {
  static const ClientFixtures f = [] {
    ClientFixtures x;
    x.dir = std::string(CURBSIDE_BINARY_DIR) + "/test-tmp/" +
            ::testing::UnitTest::GetInstance()->current_test_suite()->name();
    std::filesystem::remove_all(x.dir);
    std::filesystem::create_directories(x.dir);
    x.tree = x.dir + "/tree";
    x.bundle = x.dir + "/bundle";
    std::string out;
    EXPECT_EQ(run_tool({build_binary("curbside-synth"), "--preset", "tiny", "--seed", "3", "--out", x.tree}, &out), 0)
        << out;
    EXPECT_EQ(run_tool({build_binary("curbside-demo-bundle"), "--data", x.tree, "--out", x.bundle}, &out), 0) << out;
    return x;
  }();
  return f;
}

// Waits until the child's output contains `text`.
inline bool wait_for_output(const ChildProcess& c, const std::string& text, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (c.output().find(text) != std::string::npos) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return c.output().find(text) != std::string::npos;
}

inline std::unique_ptr<ChildProcess> start_service(const std::string& bundle,
                                                   const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv = {build_binary("curbsided"),
                                   "--model",
                                   bundle,
                                   "--instance-id",
                                   "clients-test",
                                   "--status-period-ms",
                                   "200",
                                   "--workers",
                                   "2"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  auto c = ChildProcess::spawn(argv);
  EXPECT_TRUE(c.ok());
  if (!c) return nullptr;
  EXPECT_TRUE(wait_for_output(**c, "curbsided: READY", std::chrono::seconds(30))) << (*c)->output();
  return std::move(*c);
}

// The JSON objects among the lines of `text` (other lines, e.g. stderr messages, are skipped).
inline std::vector<nlohmann::json> json_lines(const std::string& text) {
  std::vector<nlohmann::json> out;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] != '{') continue;
    auto j = nlohmann::json::parse(line, nullptr, false);
    if (!j.is_discarded()) out.push_back(std::move(j));
  }
  return out;
}

}  // namespace curbside::testing
