#include "curbside/service/frame_translation.hpp"

#include <cmath>
#include <cstring>

namespace curbside::service {
namespace {

const char* stream_name(int s) noexcept {
  switch (s) {
    case 0:
      return "attention";
    case 1:
      return "positional";
    case 2:
      return "situational";
    default:
      return "interaction";
  }
}

const std::vector<float>& stream_of(const msg::PedestrianFeatures& p, int s) noexcept {
  return s == 0 ? p.attention() : (s == 1 ? p.positional() : p.situational());
}

}  // namespace

void translate_frame(const msg::FeatureFrame& in, const ModelGeneration& model, uint64_t receive_stamp_ns,
                     FrameSlot& slot) noexcept {
  slot.vehicle_id = in.vehicle_id();
  slot.frame_seq = in.frame_seq();
  slot.source_stamp_ns = in.source_stamp_ns();
  slot.receive_stamp_ns = receive_stamp_ns;
  slot.schema_hash = in.schema_hash();
  slot.vehicle = nullptr;
  slot.error = FrameError{};
  slot.n_pedestrians = 0;
  slot.n_rows = 0;
  slot.is_observation = false;
  for (int s = 0; s < 3; ++s) slot.dims[s] = model.dims[s];

  if (in.schema_hash() != model.schema_hash) {
    slot.error.field = FrameField::schema_hash;
    slot.error.got = in.schema_hash();
    slot.error.expected = model.schema_hash;
    return;
  }
  const auto& peds = in.pedestrians();
  if (peds.empty() || peds.size() > static_cast<size_t>(kMaxPedestrians)) {
    slot.error.field = FrameField::pedestrians;
    slot.error.got = peds.size();
    slot.error.expected = static_cast<uint64_t>(kMaxPedestrians);
    return;
  }
  const int n = static_cast<int>(peds.size());
  for (int p = 0; p < n; ++p) {
    for (int s = 0; s < 3; ++s) {
      const auto& v = stream_of(peds[static_cast<size_t>(p)], s);
      if (v.size() != static_cast<size_t>(model.dims[s])) {
        slot.error =
            FrameError{FrameField::stream_size, p, s, -1, v.size(), static_cast<uint64_t>(model.dims[s]), 0.0f};
        return;
      }
      float* dst = slot.stream(p, s);
      for (int i = 0; i < model.dims[s]; ++i) {
        const float x = v[static_cast<size_t>(i)];
        if (!std::isfinite(x)) {
          slot.error = FrameError{FrameField::non_finite, p, s, i, 0, 0, x};
          return;
        }
        dst[i] = x;
      }
    }
    const uint32_t id = peds[static_cast<size_t>(p)].track_id();
    for (int q = 0; q < p; ++q) {
      if (slot.track_id[q] == id) {
        slot.error = FrameError{FrameField::duplicate_track, p, 0, q, id, 0, 0.0f};
        return;
      }
    }
    slot.track_id[p] = id;
  }
  slot.n_pedestrians = n;
  slot.n_rows = n;
}

void translate_observation_frame(const msg::ObservationFrame& in, const ModelGeneration& model,
                                 uint64_t receive_stamp_ns, FrameSlot& slot) noexcept {
  slot.vehicle_id = in.vehicle_id();
  slot.frame_seq = in.frame_seq();
  slot.source_stamp_ns = in.source_stamp_ns();
  slot.receive_stamp_ns = receive_stamp_ns;
  slot.schema_hash = model.schema_hash;  // featurised by this model's extractor on the worker
  slot.vehicle = nullptr;
  slot.error = FrameError{};
  slot.n_pedestrians = 0;
  slot.n_rows = 0;
  slot.is_observation = true;
  slot.message.clear();
  for (int s = 0; s < 3; ++s) slot.dims[s] = model.dims[s];
  slot.observation_error = translate_observation(in, slot.observation);
  if (slot.observation_error.field != ObservationField::none) {
    slot.error.field = FrameField::observation;
    return;
  }
  // Its pedestrians bound the rows it may add to a batch (the worker knows which have a window).
  int n = 0;
  for (int i = 0; i < slot.observation.n_road_users; ++i) {
    n += slot.observation.road_users[static_cast<size_t>(i)].type == data::ObjectType::pedestrian;
  }
  slot.n_pedestrians = n <= kMaxPedestrians ? n : 0;  // more: the extractor refuses it by name
}

void set_decode_error(const dds::CdrVerdict& v, FrameSlot& slot) noexcept {
  slot.n_pedestrians = 0;
  slot.n_rows = 0;
  slot.error = FrameError{};
  slot.error.field = FrameField::decode;
  slot.error.pedestrian = v.pedestrian;
  slot.error.stream = v.stream;
  slot.error.index = static_cast<int>(v.problem) << 8 | static_cast<int>(v.field);
  slot.error.got = v.got;
  slot.error.expected = v.bound;
}

FrameError frame_error_from(const PedestrianOutput& out, int ped) noexcept {
  const InputError& e = out.error;
  FrameError f;
  f.pedestrian = ped;
  f.stream = static_cast<int>(e.stream);
  if (out.status == ErrorCode::internal) {
    f.field = FrameField::non_finite_output;
  } else if (e.problem == InputProblem::wrong_size) {
    f.field = FrameField::stream_size;
    f.got = static_cast<uint64_t>(e.got);
    f.expected = static_cast<uint64_t>(e.expected);
  } else if (e.problem == InputProblem::out_of_range) {
    f.field = FrameField::out_of_range;
    f.index = e.index;
    f.value = e.value;
    f.bound = e.bound;
  } else {
    f.field = FrameField::non_finite;
    f.index = e.index;
    f.value = e.value;
  }
  return f;
}

void describe_frame_error(const FrameError& e, ErrorText& t) noexcept {
  t.clear();
  switch (e.field) {
    case FrameField::none:
      t.append("ok");
      return;
    case FrameField::schema_hash:
      t.append("schema_hash: ").append_hex(e.got).append(" does not match the model's ").append_hex(e.expected);
      return;
    case FrameField::pedestrians:
      if (e.got == 0) {
        t.append("pedestrians: empty (a frame needs 1..").append_uint(e.expected).append(")");
      } else {
        t.append("pedestrians: ")
            .append_uint(e.got)
            .append(" entries, more than MAX_PEDESTRIANS = ")
            .append_uint(e.expected);
      }
      return;
    case FrameField::stream_size:
      t.append("pedestrians[").append_int(e.pedestrian).append("].").append(stream_name(e.stream)).append(": ");
      t.append_uint(e.got).append(" values, the model expects ").append_uint(e.expected);
      return;
    case FrameField::non_finite:
      t.append("pedestrians[").append_int(e.pedestrian).append("].").append(stream_name(e.stream)).append("[");
      t.append_int(e.index).append("]: ");
      t.append(std::isnan(e.value) ? "NaN" : (e.value > 0 ? "+inf" : "-inf"));
      if (e.stream == 3) t.append(" (product of two raw features overflowed)");
      return;
    case FrameField::duplicate_track:
      t.append("pedestrians[").append_int(e.pedestrian).append("].track_id: ").append_uint(e.got);
      t.append(" repeats pedestrians[").append_int(e.index).append("]");
      return;
    case FrameField::decode: {
      dds::CdrVerdict v;
      v.problem = static_cast<dds::CdrProblem>(e.index >> 8);
      v.field = static_cast<dds::CdrField>(e.index & 0xff);
      v.pedestrian = e.pedestrian;
      v.stream = e.stream;
      v.got = e.got;
      v.bound = e.expected;
      char text[msg::MAX_MESSAGE_CHARS + 1];
      dds::describe_cdr_verdict(v, text, sizeof text);
      t.append(text);
      return;
    }
    case FrameField::frame_seq:
      t.append("frame_seq: ").append_uint(e.got).append(" is ");
      t.append_uint(e.got > e.expected ? e.got - e.expected : e.expected - e.got);
      t.append(e.got > e.expected ? " after" : " before").append(" the vehicle's last (").append_uint(e.expected);
      t.append("), more than max_seq_jump = ").append_int(e.index);
      return;
    case FrameField::source_stamp: {
      const uint64_t ms = (e.got > e.expected ? e.got - e.expected : e.expected - e.got) / 1000000;
      t.append("source_stamp_ns: ").append_uint(e.got).append(" is ").append_uint(ms);
      if (e.stream == 0) {
        t.append(" ms old, more than max_stamp_age_ms = ").append_int(e.index);
      } else {
        t.append(" ms ahead of the service's clock, more than max_stamp_skew_ms = ").append_int(e.index);
      }
      return;
    }
    case FrameField::out_of_range:
      t.append("pedestrians[").append_int(e.pedestrian).append("].").append(stream_name(e.stream)).append("[");
      t.append_int(e.index).append("]: ").append_float(e.value);
      t.append(" is out of range (|x - median| / iqr > ").append_float(e.bound).append(")");
      return;
    case FrameField::non_finite_output:
      t.append("pedestrians[").append_int(e.pedestrian).append("]: the engine's output is not finite");
      return;
    case FrameField::observation:
    case FrameField::observation_rejected:
    case FrameField::no_extractor:
      t.append("observation refused");  // the slot carries the text (describe_slot_error)
      return;
  }
}

void describe_slot_error(const FrameSlot& slot, ErrorText& t) noexcept {
  if (slot.error.field == FrameField::observation) {
    describe_observation_error(slot.observation_error, t);
  } else if (slot.error.field == FrameField::observation_rejected || slot.error.field == FrameField::no_extractor) {
    t.clear();
    t.append(slot.message.c_str());
  } else {
    describe_frame_error(slot.error, t);
  }
}

void prepare_intent(msg::IntentFrame& intent) { intent.pedestrians().reserve(msg::MAX_PEDESTRIANS); }
void prepare_intent(curbside_msgs::msg::dds_::IntentFrame_& intent) {
  intent.pedestrians().reserve(msg::MAX_PEDESTRIANS);
}

namespace {

void fill_intent_header(uint32_t vehicle_id, uint64_t frame_seq, uint64_t source_stamp_ns, uint64_t receive_stamp_ns,
                        const ModelGeneration& model, msg::IntentFrame& intent) noexcept {
  intent.vehicle_id(vehicle_id);
  intent.frame_seq(frame_seq);
  intent.source_stamp_ns(source_stamp_ns);
  intent.receive_stamp_ns(receive_stamp_ns);
  intent.infer_stamp_ns(0);
  intent.publish_stamp_ns(0);
  intent.model().name() = model.name.c_str();
  intent.model().weights_sha256() = model.weights_sha256.c_str();
  intent.status(msg::STATUS_OK);
  intent.status_message() = "";
  intent.pedestrians().clear();
}

}  // namespace

void fill_intent_header(const FrameSlot& slot, const ModelGeneration& model, msg::IntentFrame& intent) noexcept {
  fill_intent_header(slot.vehicle_id, slot.frame_seq, slot.source_stamp_ns, slot.receive_stamp_ns, model, intent);
}

void fill_intent_header(const ShedNotice& notice, const ModelGeneration& model, msg::IntentFrame& intent) noexcept {
  fill_intent_header(notice.vehicle_id, notice.frame_seq, notice.source_stamp_ns, notice.receive_stamp_ns, model,
                     intent);
}

void fill_intent_failure(msg::StatusCode code, const char* message, msg::IntentFrame& intent) noexcept {
  intent.status(code);
  intent.status_message() = message;
  intent.pedestrians().clear();
}

msg::DecisionReason decision_reason(const PedestrianOutput& o) noexcept {
  switch (o.reason) {
    case AbstainReason::out_of_distribution:
      return msg::REASON_OUT_OF_DISTRIBUTION;
    case AbstainReason::ambiguous:
      return msg::REASON_AMBIGUOUS;
    case AbstainReason::none:
      break;
  }
  // An abstaining row always has a reason (the engine's rule); a rejected one is never an OK
  // pedestrian. Out of distribution is the conservative reading of an abstain without one.
  return o.abstain ? msg::REASON_OUT_OF_DISTRIBUTION : msg::REASON_CONFIDENT;
}

void fill_insufficient_history(uint32_t track_id, msg::PedestrianIntent& d) noexcept {
  d.track_id(track_id);
  d.p_raw(0.5f);
  d.p_cal(0.5f);
  d.confidence(0.5f);
  d.decision(msg::DECISION_ABSTAIN);
  d.reason(msg::REASON_INSUFFICIENT_HISTORY);
  d.kl_score(0.0f);
  d.d2(0.0f);
  d.d2_class(0.0f);
  d.kl_percentile(0.0f);
  d.d2_percentile(0.0f);
  d.d2_class_percentile(0.0f);
  for (float& a : d.attention()) a = 0.25f;
}

void fill_intent_pedestrians(const FrameSlot& slot, const PedestrianOutput* out, msg::IntentFrame& intent) noexcept {
  auto& peds = intent.pedestrians();
  peds.resize(static_cast<size_t>(slot.n_pedestrians));  // within the reserved capacity
  int row = 0;
  for (int p = 0; p < slot.n_pedestrians; ++p) {
    msg::PedestrianIntent& d = peds[static_cast<size_t>(p)];
    if (slot.is_observation && !slot.has_window[p]) {
      fill_insufficient_history(slot.track_id[p], d);
      continue;
    }
    const PedestrianOutput& o = out[row++];
    d.track_id(slot.track_id[p]);
    d.p_raw(o.p_raw);
    d.p_cal(o.p_cal);
    d.confidence(o.confidence);
    d.decision(o.abstain ? msg::DECISION_ABSTAIN : (o.crossing ? msg::DECISION_CROSS : msg::DECISION_NO_CROSS));
    d.reason(decision_reason(o));
    d.kl_score(o.kl_score);
    d.d2(o.d2);
    d.d2_class(o.d2_cc);
    d.kl_percentile(o.kl_percentile);
    d.d2_percentile(o.d2_percentile);
    d.d2_class_percentile(o.d2_cc_percentile);
    for (int t = 0; t < 4; ++t) {
      for (int u = 0; u < 4; ++u) d.attention()[static_cast<size_t>(t * 4 + u)] = o.attention[t][u];
    }
  }
}

void mirror_intent(const msg::IntentFrame& in, curbside_msgs::msg::dds_::IntentFrame_& out) noexcept {
  out.vehicle_id(in.vehicle_id());
  out.frame_seq(in.frame_seq());
  out.source_stamp_ns(in.source_stamp_ns());
  out.receive_stamp_ns(in.receive_stamp_ns());
  out.infer_stamp_ns(in.infer_stamp_ns());
  out.publish_stamp_ns(in.publish_stamp_ns());
  out.model_name() = in.model().name();
  out.model_weights_sha256() = in.model().weights_sha256();
  out.status(static_cast<uint8_t>(in.status()));
  out.status_message() = in.status_message();
  auto& dst = out.pedestrians();
  dst.resize(in.pedestrians().size());
  for (size_t p = 0; p < dst.size(); ++p) {
    const auto& s = in.pedestrians()[p];
    auto& d = dst[p];
    d.track_id(s.track_id());
    d.p_raw(s.p_raw());
    d.p_cal(s.p_cal());
    d.confidence(s.confidence());
    d.decision(static_cast<uint8_t>(s.decision()));
    d.reason(static_cast<uint8_t>(s.reason()));
    d.kl_score(s.kl_score());
    d.d2(s.d2());
    d.d2_class(s.d2_class());
    d.kl_percentile(s.kl_percentile());
    d.d2_percentile(s.d2_percentile());
    d.d2_class_percentile(s.d2_class_percentile());
    d.attention() = s.attention();
  }
}

}  // namespace curbside::service
