// Fast DDS Discovery Server on loopback: a real server process (fast-discovery-server from
// Debian fastdds-tools, with deploy/profiles/discovery-server-server.xml) and curbsided, this
// test's client and a curbside-dds-probe echo/ping pair, all with
// deploy/profiles/discovery-server-client.xml (no multicast, no initial peers). Without the
// server nothing matches; with it everything does and frames are answered. A baseline measures
// discovery with the loopback profile's unicast initial peers, which shows the no-server window
// is long enough to have matched if any other discovery path existed.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <map>
#include <utility>

#include <gtest/gtest.h>

#include "tests/deploy/deploy_fleet.hpp"

namespace curbside::testing {
namespace {

using namespace std::chrono_literals;
constexpr uint16_t kServerPort = 11811;  // deploy/profiles/discovery-server-*.xml
constexpr auto kNoServerWindow = 5s;     // how long clients are given to (wrongly) find each other

bool udp_port_free(uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (fd < 0) return false;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const bool ok = ::bind(fd, reinterpret_cast<sockaddr*>(&a), sizeof(a)) == 0;
  ::close(fd);
  return ok;
}

// The Debian fastdds-tools server binary (what `fastdds discovery` runs). Spawned directly so
// that a signal reaches the server itself, not the Python wrapper.
std::string server_binary() {
  for (const char* p : {"/usr/bin/fast-discovery-server", "/usr/local/bin/fast-discovery-server"}) {
    if (::access(p, X_OK) == 0) return p;
  }
  return "";
}

long ms_since(std::chrono::steady_clock::time_point t0) {
  return static_cast<long>(
      std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::steady_clock::now() - t0).count());
}

void stop(std::unique_ptr<ChildProcess>& child) {
  if (!child) return;
  child->send_signal(SIGTERM);
  child->wait_for_exit(10s);
}

TEST(DiscoveryServer, BaselineUnicastInitialPeersDiscoverWithinTheNoServerWindow) {
  use_profile("loopback.xml", "curbside_loopback");
  auto service = spawn_service("ds-baseline", {});
  ASSERT_TRUE(service);
  FleetClient client;
  ASSERT_TRUE(client.open("ds-baseline-client", {}));
  const long ms = client.wait_for_match(1, 15s);
  ASSERT_GE(ms, 0) << "loopback profile: curbsided never matched\n" << service->output();
  std::printf("[discovery] loopback profile (SIMPLE, unicast initial peers): matched in %ld ms\n", ms);
  EXPECT_LT(ms, std::chrono::duration_cast<std::chrono::milliseconds>(kNoServerWindow).count());
  stop(service);
}

TEST(DiscoveryServer, ParticipantsDiscoverEachOtherOnlyThroughTheServer) {
  const std::string server_bin = server_binary();
  ASSERT_FALSE(server_bin.empty()) << "fast-discovery-server not found: install Debian package fastdds-tools";
  ASSERT_TRUE(udp_port_free(kServerPort))
      << "UDP 127.0.0.1:" << kServerPort << " is in use (another discovery server?); this test needs it";
  use_profile("discovery-server-client.xml", "curbside_ds_client");
  FrameSource frames;
  ASSERT_TRUE(frames.open());

  // 1. No server: curbsided and this client must not find each other.
  auto service = spawn_service("ds-svc", {});
  ASSERT_TRUE(service);
  FleetClient client;
  ASSERT_TRUE(client.open("ds-client", {}));
  const auto t_no_server = std::chrono::steady_clock::now();
  int max_matched = 0;
  while (std::chrono::steady_clock::now() - t_no_server < kNoServerWindow) {
    max_matched = std::max({max_matched, client.features_matched(), client.intent_matched()});
    std::this_thread::sleep_for(50ms);
  }
  EXPECT_EQ(max_matched, 0) << "clients matched without the discovery server";

  // 2. The server (the CLI's participant is on domain 0; the clients are on this test's domain
  //    and reach it through its locator, 127.0.0.1:11811).
  auto started = ChildProcess::spawn({server_bin, "-x", kProfilesDir + "/discovery-server-server.xml"});
  ASSERT_TRUE(started.ok()) << started.status().to_string();
  auto server = std::move(*started);
  const auto t_server = std::chrono::steady_clock::now();
  const long ms = client.wait_for_match(1, 20s);
  ASSERT_GE(ms, 0) << "no match through the discovery server\nserver:\n"
                   << server->output() << "\ncurbsided:\n"
                   << service->output();
  std::printf("[discovery] discovery-server profile: matched %ld ms after the server was started\n",
              ms_since(t_server));

  // 3. Data flows directly between the clients: 4 vehicles x 10 frames, each answered once
  //    (after a warm-up vehicle's frame is answered: the match is then known both ways).
  ASSERT_TRUE(client.warm_up(frames, 900, 20s)) << service->output();
  constexpr uint32_t kVehicles = 4;
  constexpr uint64_t kFrames = 10;
  for (uint64_t seq = 0; seq < kFrames; ++seq) {
    for (uint32_t v = 0; v < kVehicles; ++v) ASSERT_TRUE(client.write(frames.make(v, seq)));
    std::this_thread::sleep_for(10ms);
  }
  ASSERT_TRUE(client.wait_for_answers(kVehicles * kFrames, 20s)) << client.answers().size() << " answers\n"
                                                                 << service->output();
  std::map<std::pair<uint32_t, uint64_t>, int> seen;
  for (const auto& a : client.answers()) {
    EXPECT_EQ(a.status(), msg::STATUS_OK) << a.status_message();
    EXPECT_EQ(a.pedestrians().size(), 2u);
    ++seen[{a.vehicle_id(), a.frame_seq()}];
  }
  EXPECT_EQ(seen.size(), kVehicles * kFrames);
  for (const auto& [key, n] : seen) EXPECT_EQ(n, 1) << "vehicle " << key.first << " frame " << key.second;

  // 4. Two more participants, the probe pair, find each other through the same server.
  const std::string probe = build_binary("curbside-dds-probe");
  auto echo = ChildProcess::spawn({probe, "echo", "--count", "100", "--duration-s", "30"});
  ASSERT_TRUE(echo.ok()) << echo.status().to_string();
  auto ping = ChildProcess::spawn({probe, "ping", "--vehicles", "4", "--count", "25", "--rate-hz", "0"});
  ASSERT_TRUE(ping.ok()) << ping.status().to_string();
  const int ping_rc = (*ping)->wait_for_exit(30s);
  EXPECT_EQ(ping_rc, 0) << (*ping)->output();
  EXPECT_EQ((*echo)->wait_for_exit(10s), 0) << (*echo)->output();
  std::printf("[discovery] probe through the server: %s", (*ping)->output().c_str());

  // 5. A participant joining while the server runs: how long discovery takes in steady state.
  FleetClient late;
  ASSERT_TRUE(late.open("ds-late-client", {}));
  const long late_ms = late.wait_for_match(1, 20s);
  ASSERT_GE(late_ms, 0) << "a late client never matched curbsided through the server";
  std::printf("[discovery] discovery-server profile, server already running: matched in %ld ms\n", late_ms);

  late.close();
  client.close();
  stop(service);
  stop(server);
}

}  // namespace
}  // namespace curbside::testing
