// Publish one vehicle frame of PSI observations and print the service's answer.
//   publish_and_listen BUNDLE PSI_TREE      (with curbsided running on the same domain)
#include <atomic>
#include <cstdio>
#include <thread>

#include "curbside/clients/client.hpp"

using namespace curbside;

int main(int argc, char** argv) {
  if (argc != 3) return std::fprintf(stderr, "usage: publish_and_listen BUNDLE PSI_TREE\n"), 2;
  auto bundle = load_bundle(argv[1]);
  auto ds = data::read_psi_tree(argv[2]);
  if (!bundle || !ds || ds->windows.empty()) return std::fprintf(stderr, "cannot read the bundle or the tree\n"), 1;
  auto builder = client::FrameBuilder::from_bundle(*bundle);
  auto net = client::make_client_participant({"example", "", -1});
  if (!builder || !net)
    return std::fprintf(stderr, "%s\n", (builder ? net.status() : builder.status()).to_string().c_str()), 1;
  std::atomic<bool> answered{false};  // an OK answer; EXPIRED (a slow first inference) or others are re-sent
  auto intent = client::IntentSubscriber::create(**net, [&answered](const msg::IntentFrame& f) {
    if (f.status() != msg::STATUS_OK) {
      std::printf("frame %llu: status %d: %s\n", static_cast<unsigned long long>(f.frame_seq()), f.status(),
                  f.status_message().c_str());
      return;
    }
    for (const auto& p : f.pedestrians())
      std::printf("track %u: p_cal %.3f decision %d\n", p.track_id(), p.p_cal(), p.decision());
    answered = true;
  });
  auto pub = client::FeaturePublisher::create(**net, &builder->schema());
  const auto patience = std::chrono::seconds(20);  // generous: discovery can be slow
  if (!intent || !pub || !(*pub)->wait_for_matched(1, patience) || !(*intent)->wait_for_matched(1, patience)) {
    return std::fprintf(stderr, "no service\n"), 1;
  }
  const data::SampleWindow& w = ds->windows[0];                          // one pedestrian, 15 observed frames
  const auto video = builder->extractor().prepare(ds->videos[w.video]);  // per-video text state, once
  for (uint64_t seq = 0; seq < 100 && !answered; ++seq) {                // re-sent until answered OK (10 s):
    builder->begin(/*vehicle_id=*/7, seq, curbside::dds::now_ns());      // a frame written during discovery is lost
    Status s = builder->add(client::replay_track_id(*ds, w), data::WindowView(*ds, w), video);
    if (s.ok()) s = (*pub)->publish(builder->frame());  // validated: sizes, bounds, schema hash
    if (!s.ok()) return std::fprintf(stderr, "%s\n", s.to_string().c_str()), 1;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));  // answers print on the subscription's thread
  }
  return answered ? 0 : 1;
}
