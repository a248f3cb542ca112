// The config loader: defaults, file, command line precedence; every error names its key.
#include "curbside/service/service_config.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

namespace curbside::service {
namespace {

Result<ServiceConfig> load(std::vector<std::string> args, LoadOutcome* outcome) {
  args.insert(args.begin(), "curbsided");
  std::vector<const char*> argv;
  for (const auto& a : args) argv.push_back(a.c_str());
  return load_service_config(static_cast<int>(argv.size()), argv.data(), outcome);
}

std::string write_file(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

// A boolean key: its default; the file's value, the opposite of it; the command line's flag over
// the file; each flag alone; a value that is not a boolean refused by the key's name.
void expect_boolean_key(const std::string& key, bool ServiceConfig::*field, bool by_default,
                        const std::string& flag_true, const std::string& flag_false) {
  SCOPED_TRACE(key);
  LoadOutcome o;
  auto dflt = load({"--model", "m", "--profile", "p.xml"}, &o);
  ASSERT_TRUE(dflt.ok()) << o.message;
  EXPECT_EQ((*dflt).*field, by_default);
  const std::string other = by_default ? "false" : "true";
  const auto file =
      write_file("cfg_" + key + ".json", R"({"model": "m", "profile": "p.xml", ")" + key + "\": " + other + "}");
  auto from_file = load({"--config", file}, &o);
  ASSERT_TRUE(from_file.ok()) << o.message;
  EXPECT_EQ((*from_file).*field, !by_default);
  auto flag_wins = load({"--config", file, by_default ? flag_true : flag_false}, &o);
  ASSERT_TRUE(flag_wins.ok()) << o.message;
  EXPECT_EQ((*flag_wins).*field, by_default);
  auto flag_alone = load({"--model", "m", "--profile", "p.xml", by_default ? flag_false : flag_true}, &o);
  ASSERT_TRUE(flag_alone.ok()) << o.message;
  EXPECT_EQ((*flag_alone).*field, !by_default);
  const auto bad =
      write_file("cfg_" + key + "_bad.json", R"({"model": "m", "profile": "p.xml", ")" + key + R"(": "yes"})");
  EXPECT_FALSE(load({"--config", bad}, &o).ok());
  EXPECT_NE(o.message.find(key), std::string::npos) << o.message;
}

TEST(ServiceConfig, TheRos2MirrorIsOffUnlessAskedFor) {
  expect_boolean_key("ros2_mirror", &ServiceConfig::ros2_mirror, false, "--ros2-mirror", "--no-ros2-mirror");
}

TEST(ServiceConfig, WorkersArePinnedUnlessTurnedOffAndTheCommandLineWins) {
  expect_boolean_key("pin_workers", &ServiceConfig::pin_workers, true, "--pin-workers", "--no-pin-workers");
}

TEST(ServiceConfig, ThePerceptionModelComesFromFileOrCommandLineAndAnEmptyOneTurnsItOff) {
  LoadOutcome o;
  auto none = load({"--model", "m", "--profile", "p.xml"}, &o);
  ASSERT_TRUE(none.ok()) << o.message;
  EXPECT_EQ(none->perception_model, "");
  const auto file =
      write_file("cfg_perception.json", R"({"model": "m", "profile": "p.xml", "perception_model": "po"})");
  auto from_file = load({"--config", file}, &o);
  ASSERT_TRUE(from_file.ok()) << o.message;
  EXPECT_EQ(from_file->perception_model, "po");
  auto from_cli = load({"--config", file, "--perception-model", "other"}, &o);
  ASSERT_TRUE(from_cli.ok()) << o.message;
  EXPECT_EQ(from_cli->perception_model, "other");
  auto off = load({"--config", file, "--perception-model", ""}, &o);
  ASSERT_TRUE(off.ok()) << o.message;
  EXPECT_EQ(off->perception_model, "");
}

TEST(ServiceConfig, CommandLineOverridesTheFile) {
  const auto file = write_file("cfg_ok.json", R"({"model": "from-file", "workers": 3, "deadline_ms": 50,
      "partitions": ["east"], "ros2_mirror": true})");
  LoadOutcome o;
  auto c = load(
      {"--config", file, "--model", "from-cli", "--profile", "p.xml", "--max-batch", "128", "--no-ros2-mirror"}, &o);
  ASSERT_TRUE(c.ok()) << o.message;
  EXPECT_EQ(c->model, "from-cli");
  EXPECT_EQ(c->workers, 3);
  EXPECT_EQ(c->deadline_ms, 50);
  EXPECT_EQ(c->max_batch, 128);
  EXPECT_EQ(c->profile, "p.xml");
  EXPECT_EQ(c->qos, "qos.xml");  // beside the profile
  EXPECT_FALSE(c->ros2_mirror);
  ASSERT_EQ(c->partitions.size(), 1u);
  EXPECT_EQ(c->partitions[0], "east");
}

TEST(ServiceConfig, MetricsListenComesFromFileOrCommandLineAndIsChecked) {
  const auto file = write_file("cfg_metrics.json", R"({"model": "m", "metrics_listen": "127.0.0.1:9464"})");
  LoadOutcome o;
  auto c = load({"--config", file, "--profile", "p.xml"}, &o);
  ASSERT_TRUE(c.ok()) << o.message;
  EXPECT_EQ(c->metrics_listen, "127.0.0.1:9464");
  auto cli = load({"--config", file, "--profile", "p.xml", "--metrics-listen", "127.0.0.1:0"}, &o);
  ASSERT_TRUE(cli.ok()) << o.message;
  EXPECT_EQ(cli->metrics_listen, "127.0.0.1:0");
  auto bad = load({"--model", "m", "--profile", "p.xml", "--metrics-listen", "localhost:9464"}, &o);
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.message.find("metrics_listen: host 'localhost' is not a dotted IPv4 address"), std::string::npos)
      << o.message;
}

TEST(ServiceConfig, UnknownKeyIsRefusedByName) {
  const auto file = write_file("cfg_typo.json", R"({"model": "m", "wrokers": 2})");
  LoadOutcome o;
  auto c = load({"--config", file, "--profile", "p.xml"}, &o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.message.find("cfg_typo.json: unknown key 'wrokers'"), std::string::npos) << o.message;
}

TEST(ServiceConfig, WrongTypeIsRefusedByName) {
  const auto file = write_file("cfg_type.json", R"({"model": "m", "queue_capacity": "many"})");
  LoadOutcome o;
  auto c = load({"--config", file, "--profile", "p.xml"}, &o);
  ASSERT_FALSE(c.ok());
  EXPECT_NE(o.message.find("queue_capacity: expected an integer"), std::string::npos) << o.message;
}

// A setting of an earlier version is refused with what to do, not as an unknown key.
TEST(ServiceConfig, TheRemovedMaxDelayUsIsRefusedSayingWhy) {
  const auto file = write_file("cfg_old.json", R"({"model": "m", "max_delay_us": 200})");
  LoadOutcome o;
  auto c = load({"--config", file, "--profile", "p.xml"}, &o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.message.find("max_delay_us: no longer a setting"), std::string::npos) << o.message;
  EXPECT_NE(o.message.find("delete the key"), std::string::npos) << o.message;
}

TEST(ServiceConfig, OutOfRangeValueNamesKeyAndRange) {
  LoadOutcome o;
  auto c = load({"--model", "m", "--profile", "p.xml", "--workers", "40"}, &o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.message.find("workers: 40 is outside 1..16"), std::string::npos) << o.message;
  auto d = load({"--model", "m", "--profile", "p.xml", "--max-batch", "8"}, &o);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(o.message.find("max_batch: 8 is outside 64..4096"), std::string::npos) << o.message;
}

TEST(ServiceConfig, MaxObservedVehiclesDefaultsTo256AndFitsAnyTable) {
  LoadOutcome o;
  auto c = load({"--model", "m", "--profile", "p.xml", "--max-vehicles", "12"}, &o);
  ASSERT_TRUE(c.ok()) << o.message;  // 256 > 12 is allowed: the table bounds it
  EXPECT_EQ(c->max_observed_vehicles, 256);
  EXPECT_EQ(c->observations_topic, "curbside/observations");
  auto d = load({"--model", "m", "--profile", "p.xml", "--max-observed-vehicles", "3"}, &o);
  ASSERT_TRUE(d.ok()) << o.message;
  EXPECT_EQ(d->max_observed_vehicles, 3);
}

TEST(ServiceConfig, OwnershipStrengthIsSharedUnlessGiven) {
  LoadOutcome o;
  auto plain = load({"--model", "m", "--profile", "p.xml"}, &o);
  ASSERT_TRUE(plain.ok()) << o.message;
  EXPECT_EQ(plain->ownership_strength, -1);  // SHARED: every existing reader keeps matching
  const auto file = write_file("cfg_ha.json", R"({"model": "m", "ownership_strength": 10})");
  auto from_file = load({"--config", file, "--profile", "p.xml"}, &o);
  ASSERT_TRUE(from_file.ok()) << o.message;
  EXPECT_EQ(from_file->ownership_strength, 10);
  auto cli = load({"--config", file, "--profile", "p.xml", "--ownership-strength", "0"}, &o);
  ASSERT_TRUE(cli.ok()) << o.message;
  EXPECT_EQ(cli->ownership_strength, 0);  // 0 is a valid (weakest) EXCLUSIVE strength
}

TEST(ServiceConfig, BadOwnershipStrengthIsRefusedByName) {
  LoadOutcome o;
  auto c = load({"--model", "m", "--profile", "p.xml", "--ownership-strength", "-5"}, &o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.message.find("ownership_strength: -5 is outside 0..2147483647"), std::string::npos) << o.message;
  const auto file = write_file("cfg_ha_type.json", R"({"model": "m", "ownership_strength": "high"})");
  auto d = load({"--config", file, "--profile", "p.xml"}, &o);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(o.exit_code, 1);
  EXPECT_NE(o.message.find("cfg_ha_type.json: ownership_strength: expected an integer"), std::string::npos)
      << o.message;
}

TEST(ServiceConfig, MissingModelIsRefused) {
  LoadOutcome o;
  auto c = load({"--profile", "p.xml"}, &o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.message.find("model: required"), std::string::npos) << o.message;
}

TEST(ServiceConfig, UnknownOptionExitsWithTwo) {
  LoadOutcome o;
  auto c = load({"--model", "m", "--wrkers", "2"}, &o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(o.exit_code, 2);
  EXPECT_NE(o.message.find("--wrkers"), std::string::npos) << o.message;
}

TEST(ServiceConfig, HelpExitsWithZeroAndListsTheOverrides) {
  LoadOutcome o;
  auto c = load({"--help"}, &o);
  ASSERT_FALSE(c.ok());
  EXPECT_EQ(o.exit_code, 0);
  for (const char* opt : {"--model", "--profile", "--domain", "--workers", "--max-batch", "--queue-capacity",
                          "--deadline-ms", "--perception-model"}) {
    EXPECT_NE(o.message.find(opt), std::string::npos) << opt;
  }
}

TEST(ServiceConfig, WorkersDefaultToOnePerCore) {
  LoadOutcome o;
  auto c = load({"--model", "m", "--profile", "p.xml"}, &o);
  ASSERT_TRUE(c.ok()) << o.message;
  EXPECT_GE(c->workers, 1);
  EXPECT_LE(c->workers, 16);
}

}  // namespace
}  // namespace curbside::service

namespace curbside::service {
namespace {

TEST(ServiceConfig, TheShippedExampleConfigIsValid) {
  std::ifstream in(std::string(CURBSIDE_SOURCE_DIR) + "/deploy/curbsided.example.json");
  ASSERT_TRUE(in.good());
  std::stringstream text;
  text << in.rdbuf();
  ServiceConfig c;
  c.instance_id = "example";
  ASSERT_TRUE(apply_config_json(text.str(), "curbsided.example.json", c).ok());
  EXPECT_EQ(c.workers, 2);
  EXPECT_EQ(c.max_batch, 128);
  EXPECT_EQ(c.perception_model, "model/perception-only");
  EXPECT_TRUE(validate(c).ok()) << validate(c).message();
}

}  // namespace
}  // namespace curbside::service
