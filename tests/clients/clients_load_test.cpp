// curbside-load's numbers agree with the service's own status counters over the same interval
// (light load: nothing lost, shed or expired, so every count must match exactly).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "tests/clients/clients_harness.hpp"

namespace curbside::testing {
namespace {

std::map<std::string, std::string> read_csv_row(const std::string& path) {
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::map<std::string, std::string> out;
  std::istringstream h(header), r(row);
  std::string k, v;
  while (std::getline(h, k, ',') && std::getline(r, v, ',')) out[k] = v;
  return out;
}

TEST(ClientsLoad, CountsMatchTheServiceStatusCounters) {
  const auto& f = fixtures();
  auto service = start_service(f.bundle, {"--deadline-ms", "0"});
  ASSERT_TRUE(service);
  const std::string csv = f.dir + "/load.csv";
  std::string out;
  ASSERT_EQ(
      run_tool({build_binary("curbside-load"), "--model", f.bundle, "--vehicles", "3", "--pedestrians", "4",
                "--rate-hz", "20", "--duration-s", "2", "--csv", csv, "--service-pid", std::to_string(service->pid())},
               &out),
      0)
      << out;
  auto row = read_csv_row(csv);
  ASSERT_FALSE(row.empty()) << out;
  const long sent = std::stol(row["sent"]);
  EXPECT_EQ(sent, 3 * 40);               // 3 vehicles x 20 Hz x 2 s
  EXPECT_EQ(row["schedule"], "spread");  // the default: vehicles at phases 0, 1/3, 2/3 of a period
  EXPECT_EQ(row["answers"], row["sent"]) << out;
  EXPECT_EQ(row["lost"], "0");
  EXPECT_EQ(row["ok"], row["sent"]);
  EXPECT_EQ(std::stol(row["svc_received"]), sent) << out;
  EXPECT_EQ(std::stol(row["svc_answered"]), sent) << out;
  EXPECT_EQ(row["svc_expired"], row["expired"]);
  EXPECT_EQ(row["svc_shed"], row["overloaded"]);
  EXPECT_EQ(row["svc_skipped"], "0");
  EXPECT_GT(std::stod(row["p99_us"]), 0.0);
  EXPECT_GE(std::stod(row["p99_us"]), std::stod(row["p50_us"]));
  EXPECT_GE(std::stod(row["service_cpu_pct"]), 0.0);  // read from /proc/<pid>/stat
  service->send_signal(SIGTERM);
  EXPECT_EQ(service->wait_for_exit(std::chrono::seconds(20)), 0);
}

// --observations: the vehicles send raw observations of walking pedestrians and the service
// featurises them; the counts agree as for feature frames.
TEST(ClientsLoad, ObservationsCountsMatchTheServiceStatusCounters) {
  const auto& f = fixtures();
  auto service = start_service(f.bundle, {"--deadline-ms", "0"});
  ASSERT_TRUE(service);
  const std::string csv = f.dir + "/load_observations.csv";
  std::remove(csv.c_str());
  std::string out;
  ASSERT_EQ(run_tool({build_binary("curbside-load"), "--model", f.bundle, "--observations", "--vehicles", "3",
                      "--pedestrians", "4", "--rate-hz", "30", "--duration-s", "2", "--csv", csv},
                     &out),
            0)
      << out;
  auto row = read_csv_row(csv);
  ASSERT_FALSE(row.empty()) << out;
  EXPECT_EQ(row["mode"], "observations");
  const long sent = std::stol(row["sent"]);
  EXPECT_EQ(sent, 3 * 60);  // 3 vehicles x 30 Hz x 2 s
  EXPECT_EQ(row["answers"], row["sent"]) << out;
  EXPECT_EQ(row["ok"], row["sent"]) << out;
  EXPECT_EQ(std::stol(row["svc_received"]), sent) << out;
  EXPECT_EQ(std::stol(row["svc_answered"]), sent) << out;
  EXPECT_EQ(row["svc_skipped"], "0");
  service->send_signal(SIGTERM);
  EXPECT_EQ(service->wait_for_exit(std::chrono::seconds(20)), 0);
}

// --observations sends raw observations to curbsided: neither --echo nor --replay goes with it.
TEST(ClientsLoad, ObservationsRefuseEchoAndReplay) {
  const auto& f = fixtures();
  std::string out;
  EXPECT_EQ(run_tool({build_binary("curbside-load"), "--model", f.bundle, "--observations", "--echo"}, &out), 2) << out;
  EXPECT_NE(out.find("excludes"), std::string::npos) << out;
  EXPECT_EQ(run_tool({build_binary("curbside-load"), "--model", f.bundle, "--observations", "--replay", f.tree}, &out),
            2)
      << out;
}

}  // namespace
}  // namespace curbside::testing
