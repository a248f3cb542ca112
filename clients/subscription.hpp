// Subscription<PubSubType>: a typed subscriber that either calls a callback for every sample on a
// thread it owns (a WaitSet loop, never the transport's listener thread) or, without a callback,
// is polled by the caller. It also reports how many matched writers are alive (liveliness QoS).
// IntentSubscriber and StatusSubscriber are the two instances every Curbside client uses.
//   auto sub = IntentSubscriber::create(*participant, [](const msg::IntentFrame& f) { ... });
//   auto poll = StatusSubscriber::create(*participant);  std::vector<msg::ServiceStatus> got;
//   (*poll)->poll(got, std::chrono::milliseconds(100));
// Thread safety: with a callback, the callback runs on the subscription's thread, one sample at a
// time, and the destructor joins it (do not destroy the subscription from inside its callback).
// Without one, a single thread calls poll(). alive_writers()/matched() from any thread.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <fastdds/dds/core/status/LivelinessChangedStatus.hpp>

#include "curbside/base/status.hpp"
#include "curbside/dds/reader.hpp"
#include "curbside/idl/curbsidePubSubTypes.h"

namespace curbside::client {

template <typename PubSubType>
class Subscription {
 public:
  using Sample = typename PubSubType::type;
  using Callback = std::function<void(const Sample&)>;

  // `callback` empty: polling mode.
  [[nodiscard]] static Result<std::unique_ptr<Subscription>> create(dds::Participant& participant,
                                                                    const std::string& topic,
                                                                    const std::string& qos_profile,
                                                                    Callback callback = {}) {
    auto reader = dds::Reader<PubSubType>::create(participant, topic, qos_profile);
    if (!reader) return reader.status();
    std::unique_ptr<Subscription> s(new Subscription(std::move(*reader), std::move(callback)));
    if (s->callback_) s->thread_ = std::thread([p = s.get()] { p->run(); });
    return s;
  }

  ~Subscription() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  Subscription(const Subscription&) = delete;
  Subscription& operator=(const Subscription&) = delete;

  // Polling mode: waits up to `timeout` for data, appends what is available; returns the count.
  size_t poll(std::vector<Sample>& out, std::chrono::milliseconds timeout) {
    if (!reader_->wait_for_data(timeout)) return 0;
    return reader_->take(out);
  }

  int matched() const { return reader_->matched(); }
  // Matched writers whose liveliness is currently asserted (0 once every writer's lease expired).
  int alive_writers() const {
    eprosima::fastdds::dds::LivelinessChangedStatus st;
    reader_->get()->get_liveliness_changed_status(st);
    return st.alive_count;
  }
  uint64_t delivered() const noexcept { return delivered_; }
  [[nodiscard]] bool wait_for_matched(int n, std::chrono::milliseconds timeout) const {
    return reader_->wait_for_matched(n, timeout);
  }

 private:
  Subscription(std::unique_ptr<dds::Reader<PubSubType>> reader, Callback callback)
      : reader_(std::move(reader)), callback_(std::move(callback)) {}

  void run() {
    std::vector<Sample> got;
    while (!stop_) {
      if (!reader_->wait_for_data(std::chrono::milliseconds(50))) continue;
      got.clear();
      reader_->take(got);
      for (const auto& s : got) {
        callback_(s);
        ++delivered_;
      }
    }
  }

  std::unique_ptr<dds::Reader<PubSubType>> reader_;
  Callback callback_;
  std::atomic<bool> stop_{false};
  std::atomic<uint64_t> delivered_{0};
  std::thread thread_;  // last: started after everything it uses, joined first
};

inline constexpr const char* kFeaturesTopic = "curbside/features";
inline constexpr const char* kObservationsTopic = "curbside/observations";
inline constexpr const char* kIntentTopic = "curbside/intent";
inline constexpr const char* kStatusTopic = "curbside/status";

// OWNERSHIP kind of the intent reader; it must equal the service's (DDS matches only equal
// kinds): shared for a service without ownership_strength, exclusive for a primary/standby shard
// (docs/deploy.md (High availability)).
enum class IntentOwnership { shared, exclusive };

inline const char* intent_reader_profile(IntentOwnership o) {
  return o == IntentOwnership::exclusive ? "curbside_intent_reader_exclusive" : "curbside_intent_reader";
}

// The two subscriptions with the service's topic names and QoS profiles (service/README.md).
struct IntentSubscriber {
  using Handle = Subscription<msg::IntentFramePubSubType>;
  [[nodiscard]] static Result<std::unique_ptr<Handle>> create(dds::Participant& p, Handle::Callback cb = {},
                                                              IntentOwnership ownership = IntentOwnership::shared) {
    return Handle::create(p, kIntentTopic, intent_reader_profile(ownership), std::move(cb));
  }
};
struct StatusSubscriber {
  using Handle = Subscription<msg::ServiceStatusPubSubType>;
  [[nodiscard]] static Result<std::unique_ptr<Handle>> create(dds::Participant& p, Handle::Callback cb = {}) {
    return Handle::create(p, kStatusTopic, "curbside_status_reader", std::move(cb));
  }
};

}  // namespace curbside::client
