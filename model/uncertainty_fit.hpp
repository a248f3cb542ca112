// Fits a bundle's uncertainty reference (model.json `uncertainty`; docs/model.md "Uncertainty"):
// runs the serving engine over the raw windows of a reference split (a feature dataset's
// validation split) and computes the quantile table of each anomaly score (kl, d2, d2_cc) and the
// ambiguity margin: windows in distribution (by the bundle's abstain_threshold) whose p_cal lies
// within it of the decision threshold abstain, closest first, so that both reasons together leave
// decided_coverage of the windows decided. The bundle's own uncertainty section, if any,
// plays no part. Used by the trainer's export and `curbside-model fit-uncertainty`.
//   auto fit = fit_uncertainty(bundle, samples.data(), n, UncertaintyFitOptions{});  // Result<UncertaintyFit>
//   if (fit) bundle.config.uncertainty = fit->reference;
// Thread safety: pure function (builds its own Model and Workspace).
#pragma once

#include <cstdint>
#include <string>

#include "curbside/model/bundle.hpp"
#include "curbside/model/inference_types.hpp"

namespace curbside {

struct UncertaintyFitOptions {
  std::string split = "val";      // recorded as uncertainty.split: which windows these are
  float decided_coverage = 0.8f;  // fraction of the windows left decided by both gates, in (0, 1]
  int knots = kQuantileKnots;     // per table, kMinQuantileKnots..kMaxQuantileKnots
  int batch = 256;                // engine batch size (does not change the result)
};

struct UncertaintyFit {
  UncertaintyReference reference;
  int64_t rows = 0;                 // windows given
  int64_t refused = 0;              // answered with a status other than ok (not in any table)
  int64_t out_of_distribution = 0;  // ok windows with d2_cc > abstain_threshold
  int64_t ambiguous = 0;            // in-distribution windows within the fitted ambiguity margin
};

// invalid_argument (naming the option) for bad options; invalid_argument if the bundle fails
// check_bundle (uncertainty aside) or no window is answered ok. If every ok window is out of
// distribution, or the out-of-distribution gate alone leaves no more than decided_coverage
// decided, the ambiguity margin is 0: no window is ever ambiguous.
[[nodiscard]] Result<UncertaintyFit> fit_uncertainty(const Bundle& bundle, const RawSample* samples, int64_t n,
                                                     const UncertaintyFitOptions& options);

}  // namespace curbside
