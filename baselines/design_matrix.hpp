// The reference learners' design matrix: the raw attention, positional and situational streams
// of a feature split and the interaction products of the schema's pair list (MODEL.md §1), one
// row per window, exactly the inputs the intent model sees before its scalers.
//   Eigen::MatrixXd x = design_matrix(split, schema, kAllStreams);
//   std::vector<int> y = binary_labels(split);
// Thread safety: pure functions over values.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/model/feature_schema.hpp"

namespace curbside::baselines {

using StreamSelection = std::array<bool, 4>;  // attention, positional, situational, interaction
inline constexpr StreamSelection kAllStreams = {true, true, true, true};

// n × (selected dims) in stream order a, p, s, then the interactions raw[u] · raw[v].
Eigen::MatrixXd design_matrix(const data::FeatureSplit& split, const FeatureSchema& schema, const StreamSelection& use);

// label > 0.5 as 0/1, one per window.
std::vector<int> binary_labels(const data::FeatureSplit& split);

}  // namespace curbside::baselines
