#include "curbside/clients/answer_tally.hpp"

#include "curbside/idl/curbside.h"

namespace curbside::client {

AnswerTally::AnswerTally(size_t vehicles)
    : answered_(vehicles), measured_from_(vehicles, UINT64_MAX), warm_(vehicles, 0) {}

const char* stage_name(Stage s) noexcept {
  switch (s) {
    case Stage::to_service:
      return "to service";
    case Stage::in_service:
      return "in service";
    case Stage::answer:
      return "answer";
    case Stage::back:
      return "back";
    case Stage::count:
      break;
  }
  return "?";
}

void AnswerTally::on_answer(uint32_t vehicle, uint64_t seq, uint64_t source_ns, int status, uint64_t now_ns,
                            const ServiceStamps* stamps) {
  std::lock_guard<std::mutex> lock(mu_);
  if (vehicle >= answered_.size()) return;
  if (seq < measured_from_[vehicle]) {
    warm_[vehicle] = 1;
    return;
  }
  auto& got = answered_[vehicle];
  if (seq >= got.size()) got.resize(seq + 1024, 0);
  if (got[seq]++) {
    ++counts_.duplicates;
    return;
  }
  ++counts_.count;
  latency_us_.add(now_ns >= source_ns ? static_cast<double>(now_ns - source_ns) / 1e3 : 0.0);
  if (status == msg::STATUS_OK && stamps && source_ns <= stamps->receive_ns && stamps->receive_ns <= stamps->infer_ns &&
      stamps->infer_ns <= stamps->publish_ns && stamps->publish_ns <= now_ns) {
    const uint64_t edges[] = {source_ns, stamps->receive_ns, stamps->infer_ns, stamps->publish_ns, now_ns};
    for (int i = 0; i < static_cast<int>(Stage::count); ++i) {
      stage_us_[i].add(static_cast<double>(edges[i + 1] - edges[i]) / 1e3);
    }
  }
  if (status == msg::STATUS_OK)
    ++counts_.ok;
  else if (status == msg::STATUS_EXPIRED)
    ++counts_.expired;
  else if (status == msg::STATUS_OVERLOADED)
    ++counts_.overloaded;
  else if (status == msg::STATUS_INVALID_ARGUMENT)
    ++counts_.invalid;
  else
    ++counts_.other;
}

std::vector<uint8_t> AnswerTally::warm() const {
  std::lock_guard<std::mutex> lock(mu_);
  return warm_;
}

void AnswerTally::start_measuring(const std::vector<uint64_t>& first_seq) {
  std::lock_guard<std::mutex> lock(mu_);
  for (size_t v = 0; v < measured_from_.size() && v < first_seq.size(); ++v) measured_from_[v] = first_seq[v];
}

void AnswerTally::clear_step() {
  std::lock_guard<std::mutex> lock(mu_);
  latency_us_.clear();
  for (auto& st : stage_us_) st.clear();
  counts_ = AnswerSummary{};
}

uint64_t AnswerTally::answers() const {
  std::lock_guard<std::mutex> lock(mu_);
  return counts_.count;
}

AnswerSummary AnswerTally::summary() const {
  std::lock_guard<std::mutex> lock(mu_);
  AnswerSummary s = counts_;
  s.p50_us = latency_us_.percentile(0.5);
  s.p90_us = latency_us_.percentile(0.9);
  s.p99_us = latency_us_.percentile(0.99);
  s.p999_us = latency_us_.percentile(0.999);
  s.max_us = latency_us_.max();
  for (int i = 0; i < static_cast<int>(Stage::count); ++i) {
    s.stages[i] = StageSummary{stage_us_[i].count(), stage_us_[i].percentile(0.5), stage_us_[i].percentile(0.99)};
  }
  return s;
}

}  // namespace curbside::client
