// A sanity baseline on extracted features: L2-regularised logistic regression (Newton/IRLS on
// standardised features) over the chosen streams, interactions computed from the schema's pair
// list as MODEL.md §1 does. Used by the end-to-end test and by curbside-synth-bench.
//   LogisticBaseline lr = fit_logistic(train, schema, {true, true, true, true});
//   std::vector<double> p = lr.predict(val);
// Thread safety: immutable after fitting.
#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/model/feature_schema.hpp"

namespace curbside::data::synth {

using StreamSelection = std::array<bool, 4>;  // attention, positional, situational, interaction

// Row-major design matrix of the selected streams (raw values; interactions = products).
Eigen::MatrixXd design_matrix(const FeatureSplit& split, const FeatureSchema& schema, const StreamSelection& use);

struct LogisticBaseline {
  StreamSelection use{true, true, true, true};
  Eigen::VectorXd mean, scale, weights;  // weights: [bias, w...] on standardised features
  double bias = 0;
  std::vector<double> predict(const FeatureSplit& split, const FeatureSchema& schema) const;
};

LogisticBaseline fit_logistic(const FeatureSplit& train, const FeatureSchema& schema, const StreamSelection& use,
                              double l2 = 1.0, int iterations = 25);

}  // namespace curbside::data::synth
