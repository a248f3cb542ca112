// The trade-off figure of curbside-eval-planner: for each policy its curve of false-yield rate
// against time-weighted recall (left panel) and against the mean delay to the first YIELD
// (right panel), its matched operating point as a filled dot, and the target false-yield rate
// as a dashed line. Drawn with OpenCV (core, imgproc), written as a PNG (imgcodecs).
//   std::vector<FigureSeries> s = {{"kinematic", {200, 60, 0}, curve, chosen}};
//   Status st = write_tradeoff_figure(s, {"psi2 seed 1, test, ego/normal", 0.10}, "tradeoff.png");
// Thread safety: pure function.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "curbside/base/status.hpp"
#include "curbside/planning/operating_point.hpp"

namespace curbside::planning {

struct FigureSeries {
  std::string name;
  std::array<int, 3> rgb{0, 0, 0};
  std::vector<CurvePoint> curve;  // drawn in threshold order; points with a NaN coordinate are skipped
  CurvePoint chosen;              // the matched operating point
};

struct FigureLabels {
  std::string title;
  double target_false_yield = 0.10;
};

constexpr int kTradeoffFigureWidth = 1400;
constexpr int kTradeoffFigureHeight = 560;

// unavailable naming the path when the PNG cannot be written.
[[nodiscard]] Status write_tradeoff_figure(const std::vector<FigureSeries>& series, const FigureLabels& labels,
                                           const std::string& png_path);

}  // namespace curbside::planning
