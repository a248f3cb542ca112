#include "curbside/planning/tradeoff_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace curbside::planning {
namespace {

const cv::Scalar kBlack(0, 0, 0), kGrey(200, 200, 200), kDark(90, 90, 90);

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.45, const cv::Scalar& c = kBlack) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, 1, cv::LINE_AA);
}

std::string fmt(double v, const char* f) {
  char b[32];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

// One panel: x = false-yield rate in [0, 1], y in [0, y_max].
struct Panel {
  cv::Rect r;
  double y_max;
  cv::Point px(double x, double y) const {
    return {r.x + static_cast<int>(std::lround(x * r.width)),
            r.y + r.height - static_cast<int>(std::lround(std::min(y, y_max) / y_max * r.height))};
  }
};

void axes(cv::Mat& img, const Panel& p, const std::string& y_name, const char* y_fmt, double target) {
  for (int k = 0; k <= 10; ++k) {
    const double x = k / 10.0, y = p.y_max * k / 10.0;
    cv::line(img, p.px(x, 0), p.px(x, p.y_max), kGrey, 1);
    cv::line(img, p.px(0, y), p.px(1, y), kGrey, 1);
    if (k % 2 == 0) {
      text(img, fmt(x, "%.1f"), p.px(x, 0) + cv::Point(-10, 18));
      text(img, fmt(y, y_fmt), p.px(0, y) + cv::Point(-40, 5));
    }
  }
  cv::rectangle(img, p.r, kBlack, 1);
  for (int y = p.r.y; y < p.r.y + p.r.height; y += 10) {  // the target false-yield rate, dashed
    const int x = p.px(target, 0).x;
    cv::line(img, {x, y}, {x, std::min(y + 5, p.r.y + p.r.height)}, kDark, 1);
  }
  text(img, "false-yield rate (YIELD while label 0)", {p.r.x + p.r.width / 2 - 140, p.r.y + p.r.height + 40}, 0.5);
  text(img, y_name, {p.r.x, p.r.y - 10}, 0.5);
}

void curve(cv::Mat& img, const Panel& p, const FigureSeries& s, bool delay) {
  const cv::Scalar c(s.rgb[2], s.rgb[1], s.rgb[0]);
  auto y_of = [&](const PlanningMeasures& m) { return delay ? m.mean_delay_s : m.recall; };
  bool have = false;
  cv::Point last;
  for (const CurvePoint& q : s.curve) {
    const double x = q.measures.false_yield, y = y_of(q.measures);
    if (!std::isfinite(x) || !std::isfinite(y)) continue;
    const cv::Point pt = p.px(x, y);
    if (have) cv::line(img, last, pt, c, 2, cv::LINE_AA);
    last = pt;
    have = true;
  }
  const double x = s.chosen.measures.false_yield, y = y_of(s.chosen.measures);
  if (std::isfinite(x) && std::isfinite(y)) {
    cv::circle(img, p.px(x, y), 6, c, cv::FILLED, cv::LINE_AA);
    cv::circle(img, p.px(x, y), 6, kBlack, 1, cv::LINE_AA);
  }
}

}  // namespace

Status write_tradeoff_figure(const std::vector<FigureSeries>& series, const FigureLabels& labels,
                             const std::string& png_path) {
  cv::Mat img(kTradeoffFigureHeight, kTradeoffFigureWidth, CV_8UC3, cv::Scalar(255, 255, 255));
  double delay_max = 0.5;
  for (const auto& s : series) {
    for (const auto& q : s.curve) {
      if (std::isfinite(q.measures.mean_delay_s)) delay_max = std::max(delay_max, q.measures.mean_delay_s);
    }
  }
  delay_max = std::ceil(delay_max / 2.5) * 2.5;  // labels every 0.5 s multiple
  const Panel left{cv::Rect(70, 60, 440, 400), 1.0}, right{cv::Rect(600, 60, 440, 400), delay_max};
  text(img, labels.title, {70, 25}, 0.6);
  axes(img, left, "time-weighted recall (YIELD while label 1)", "%.1f", labels.target_false_yield);
  axes(img, right, "mean delay to the first YIELD after a 0->1 change (s)", "%.1f", labels.target_false_yield);
  for (const auto& s : series) {
    curve(img, left, s, false);
    curve(img, right, s, true);
  }
  int y = 80;
  for (const auto& s : series) {  // legend, right of the panels
    const cv::Scalar c(s.rgb[2], s.rgb[1], s.rgb[0]);
    cv::line(img, {1075, y - 4}, {1100, y - 4}, c, 3);
    text(img, s.name, {1105, y}, 0.42);
    y += 22;
  }
  text(img, "dot: threshold matched", {1075, y + 10}, 0.4, kDark);
  text(img, "on validation; dashed:", {1075, y + 26}, 0.4, kDark);
  text(img, "target " + fmt(labels.target_false_yield, "%.2f"), {1075, y + 42}, 0.4, kDark);
  bool written = false;
  try {
    written = cv::imwrite(png_path, img);
  } catch (const cv::Exception& e) {
    return unavailable(png_path + ": cannot write the PNG: " + e.what());
  }
  if (!written) return unavailable(png_path + ": cannot write the PNG");
  return Status::ok_status();
}

}  // namespace curbside::planning
