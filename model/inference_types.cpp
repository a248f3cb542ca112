#include "model/inference_types.hpp"

#include <cmath>

namespace curbside {

std::string describe(const InputError& e) {
  const std::string s = to_string(e.stream);
  switch (e.problem) {
    case InputProblem::none: return "ok";
    case InputProblem::wrong_size:
      return s + " has " + std::to_string(e.got) + " values, expected " + std::to_string(e.expected);
    case InputProblem::non_finite:
      return s + "[" + std::to_string(e.index) + "] is " + (std::isnan(e.value) ? "NaN" : "infinite");
  }
  return "unknown input error";
}

}  // namespace curbside
