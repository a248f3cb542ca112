// The streaming tests' name for data::PsiObservationStream (data/psi_observation_stream.hpp).
#pragma once

#include "curbside/data/psi_observation_stream.hpp"

namespace curbside::testing {
using PsiVideoStream = data::PsiObservationStream;
}  // namespace curbside::testing
