// A live producer: one tracked pedestrian walking toward the lane, sent as raw observations at
// 30 Hz, and the service's answers printed. No bundle, no extractor: the service featurises.
//   live_observations      (with curbsided running on the same domain)
#include <atomic>
#include <chrono>
#include <cstdio>
#include <thread>

#include "curbside/clients/client.hpp"

using namespace curbside;

int main() {
  auto net = client::make_client_participant({"live-example", "", -1});
  if (!net) return std::fprintf(stderr, "%s\n", net.status().to_string().c_str()), 1;
  static const char* const kDecision[] = {"NO_CROSS", "CROSS", "ABSTAIN"};  // msg::Decision
  static const char* const kReason[] = {"CONFIDENT", "OUT_OF_DISTRIBUTION", "AMBIGUOUS", "INSUFFICIENT_HISTORY"};
  std::atomic<int> decided{0};  // answers once the track holds a window (15 frames)
  auto intent = client::IntentSubscriber::create(**net, [&decided](const msg::IntentFrame& f) {
    for (const auto& p : f.pedestrians()) {
      // Any peer may write on the topic: print only what the enums hold.
      if (p.decision() > msg::DECISION_ABSTAIN || p.reason() > msg::REASON_INSUFFICIENT_HISTORY) continue;
      std::printf("frame %llu track %u: p_cal %.3f %s (%s)\n", static_cast<unsigned long long>(f.frame_seq()),
                  p.track_id(), p.p_cal(), kDecision[p.decision()], kReason[p.reason()]);
      if (p.reason() != msg::REASON_INSUFFICIENT_HISTORY) ++decided;
    }
  });
  auto pub = client::ObservationPublisher::create(**net);
  const auto patience = std::chrono::seconds(20);  // generous: discovery can be slow
  if (!intent || !pub || !(*pub)->wait_for_matched(1, patience) || !(*intent)->wait_for_matched(1, patience)) {
    return std::fprintf(stderr, "no service\n"), 1;
  }
  for (int64_t n = 0; n < 90; ++n) {                        // 3 s of camera frames, as a tracker reports them
    const float x = 300.0f + 4.0f * static_cast<float>(n);  // walking right, toward the lane
    const data::RoadUser walker{data::ObjectType::pedestrian, /*track_id=*/7, {x, 400.0f, x + 40.0f, 520.0f}};
    data::ObservationFrame f;  // no descriptions, no driving decision: what a vehicle alone has
    f.stamp_ns = static_cast<int64_t>(curbside::dds::now_ns());
    f.frame_index = n;
    f.ego_speed_kmh = 25.0f;
    f.road_users = &walker;
    f.n_road_users = 1;
    const Status s = (*pub)->publish(/*vehicle_id=*/9, /*frame_seq=*/static_cast<uint64_t>(n + 1), f);
    if (!s.ok()) return std::fprintf(stderr, "%s\n", s.to_string().c_str()), 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(33));
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the last answers
  return decided > 0 ? 0 : 1;
}
