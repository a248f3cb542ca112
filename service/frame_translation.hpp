// The one place that converts between the IDL types (idl/curbside.idl, idl/curbside_ros2.idl)
// and the service's/engine's types: intake validation + copy into a FrameSlot, IntentFrame and
// its ROS 2 mirror from engine outputs, and error text. Nothing here allocates once the IDL
// objects were prepared with prepare_intent() (bounded strings are fixed_string, sequences are
// reserved to their bound).
//   translate_frame(sample, *generation, now_ns, *slot);   // slot->error says what was wrong
//   fill_intent_header(*slot, *generation, intent);  fill_intent_pedestrians(*slot, outputs, intent);
// Thread safety: pure functions over their arguments.
#pragma once

#include <cstdint>

#include "curbside/dds/cdr_prescan.hpp"
#include "curbside/idl/curbside.h"
#include "curbside/idl/curbside_ros2.h"
#include "curbside/model/inference_types.hpp"
#include "curbside/service/fixed_text.hpp"
#include "curbside/service/frame_slot.hpp"
#include "curbside/service/model_registry.hpp"

namespace curbside::service {

using ErrorText = FixedText<msg::MAX_MESSAGE_CHARS>;

// Checks, in this order, and records the first problem in slot.error: schema_hash equal to the
// model's; 1..MAX_PEDESTRIANS pedestrians; each stream's size equal to the model's; every value
// finite; track ids unique within the frame. Copies the header always and the values when valid.
void translate_frame(const msg::FeatureFrame& in, const ModelGeneration& model, uint64_t receive_stamp_ns,
                     FrameSlot& slot) noexcept;

// An ObservationFrame into a slot: the header, then translate_observation() into
// slot.observation (a refusal: FrameField::observation). n_pedestrians = its pedestrians among
// the road users (their rows are filled on the worker, Worker::featurise).
void translate_observation_frame(const msg::ObservationFrame& in, const ModelGeneration& model,
                                 uint64_t receive_stamp_ns, FrameSlot& slot) noexcept;

// Marks a frame whose sample broke an IDL bound (the guarded type support delivered only its
// header): call after translate_frame(), whose header copy it keeps.
void set_decode_error(const dds::CdrVerdict& verdict, FrameSlot& slot) noexcept;

// The engine row error of pedestrian `ped` as a FrameError (wrong_size / non_finite /
// out_of_range; a row with status internal: non_finite_output).
FrameError frame_error_from(const PedestrianOutput& out, int ped) noexcept;

// "pedestrians[3].situational[2]: NaN", "schema_hash: 0x12 does not match the model's 0x34", ...
void describe_frame_error(const FrameError& e, ErrorText& text) noexcept;
// The same for a slot, whose observation errors carry their own text.
void describe_slot_error(const FrameSlot& slot, ErrorText& text) noexcept;

// Reserves every sequence of `intent` to its IDL bound (call once per reused object).
void prepare_intent(msg::IntentFrame& intent);
void prepare_intent(curbside_msgs::msg::dds_::IntentFrame_& intent);

// Header of an answer: vehicle, frame, stamps, model id; status OK, empty message, no pedestrians.
void fill_intent_header(const FrameSlot& slot, const ModelGeneration& model, msg::IntentFrame& intent) noexcept;
void fill_intent_header(const ShedNotice& notice, const ModelGeneration& model, msg::IntentFrame& intent) noexcept;
// A non-OK answer: status and message, no pedestrians.
void fill_intent_failure(msg::StatusCode code, const char* message, msg::IntentFrame& intent) noexcept;
// The IDL reason of an answered row: AbstainReason out_of_distribution / ambiguous map to
// REASON_OUT_OF_DISTRIBUTION / REASON_AMBIGUOUS, none to REASON_CONFIDENT.
msg::DecisionReason decision_reason(const PedestrianOutput& out) noexcept;
// An OK answer: one PedestrianIntent per slot pedestrian from out[0..slot.n_rows) (decision,
// reason, scores, their percentiles, attention); an observed pedestrian without a window
// (too short a history) is ABSTAIN / REASON_INSUFFICIENT_HISTORY with no scores (docs/idl.md).
void fill_intent_pedestrians(const FrameSlot& slot, const PedestrianOutput* out, msg::IntentFrame& intent) noexcept;

// The unkeyed ROS 2 mirror of an answer.
void mirror_intent(const msg::IntentFrame& in, curbside_msgs::msg::dds_::IntentFrame_& out) noexcept;

}  // namespace curbside::service
