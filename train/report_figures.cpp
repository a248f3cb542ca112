#include "curbside/train/report_figures.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "curbside/eval/calibration.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/eval/selective.hpp"

namespace curbside::train {
namespace {

namespace fs = std::filesystem;

// Axes with ticks and a grid over [x0, x1] × [y0, y1]; lines and legend rows drawn onto them.
struct Plot {
  cv::Mat img;
  cv::Rect area;  // plotting area in pixels
  double x0, x1, y0, y1;
  Plot(const std::string& title, const std::string& xlabel, const std::string& ylabel, double xa = 0, double xb = 1,
       double ya = 0, double yb = 1)
      : img(520, 640, CV_8UC3, cv::Scalar(255, 255, 255)), area(70, 40, 540, 400), x0(xa), x1(xb), y0(ya), y1(yb) {
    cv::rectangle(img, area, cv::Scalar(0, 0, 0), 1);
    cv::putText(img, title, {70, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, xlabel, {area.x + area.width / 2 - 60, 505}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0}, 1,
                cv::LINE_AA);
    cv::putText(img, ylabel, {5, 30 + area.y + area.height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
                cv::LINE_AA);
    for (int k = 0; k <= 5; ++k) {
      const double fx = x0 + (x1 - x0) * k / 5.0, fy = y0 + (y1 - y0) * k / 5.0;
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.2f", fx);
      const cv::Point px = at(fx, y0);
      cv::line(img, px, px + cv::Point(0, 5), {0, 0, 0});
      cv::putText(img, buf, px + cv::Point(-16, 22), cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
      std::snprintf(buf, sizeof buf, "%.2f", fy);
      const cv::Point py = at(x0, fy);
      cv::line(img, py, py - cv::Point(5, 0), {0, 0, 0});
      cv::putText(img, buf, py + cv::Point(-45, 4), cv::FONT_HERSHEY_SIMPLEX, 0.4, {0, 0, 0}, 1, cv::LINE_AA);
      cv::line(img, at(fx, y0), at(fx, y1), {230, 230, 230});
      cv::line(img, at(x0, fy), at(x1, fy), {230, 230, 230});
    }
    cv::rectangle(img, area, cv::Scalar(0, 0, 0), 1);
  }
  cv::Point at(double x, double y) const {
    const double fx = (x - x0) / (x1 - x0), fy = (y - y0) / (y1 - y0);
    return {area.x + static_cast<int>(std::lround(fx * area.width)),
            area.y + area.height - static_cast<int>(std::lround(fy * area.height))};
  }
  void line(const std::vector<double>& xs, const std::vector<double>& ys, const cv::Scalar& color, int thick = 2) {
    std::vector<cv::Point> pts;
    for (size_t i = 0; i < xs.size(); ++i) pts.push_back(at(xs[i], ys[i]));
    if (pts.size() >= 2) cv::polylines(img, pts, false, color, thick, cv::LINE_AA);
  }
  void legend(int row, const std::string& text, const cv::Scalar& color) {
    const cv::Point p(area.x + 12, area.y + 22 + 20 * row);
    cv::line(img, p, p + cv::Point(24, 0), color, 3);
    cv::putText(img, text, p + cv::Point(30, 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1, cv::LINE_AA);
  }
  bool save(const fs::path& p) const { return cv::imwrite(p.string(), img); }
};

const cv::Scalar kBlue(200, 90, 30), kOrange(30, 130, 240), kGray(150, 150, 150), kGreen(60, 160, 60);

}  // namespace

bool plot_reliability(const std::vector<double>& p_raw, const std::vector<double>& p_cal, double tau,
                      const std::vector<int>& y, const fs::path& file) {
  Plot pl("Reliability (class-1 probability, 15 bins, test, best seed)", "predicted probability", "observed");
  pl.line({0, 1}, {0, 1}, kGray, 1);
  const auto raw = eval::reliability_class1(p_raw, y);
  const auto cal = eval::reliability_class1(p_cal, y);
  auto draw = [&](const std::vector<eval::ReliabilityBin>& bins, const cv::Scalar& c) {
    std::vector<double> xs, ys;
    for (const auto& b : bins) {
      if (b.count == 0) continue;
      xs.push_back(b.mean_confidence);
      ys.push_back(b.mean_outcome);
      cv::circle(pl.img, pl.at(b.mean_confidence, b.mean_outcome), 4, c, cv::FILLED, cv::LINE_AA);
    }
    pl.line(xs, ys, c);
  };
  draw(raw, kOrange);
  draw(cal, kBlue);
  char buf[96];
  std::snprintf(buf, sizeof buf, "raw (ECE %.3f)", eval::ece(raw));
  pl.legend(0, buf, kOrange);
  std::snprintf(buf, sizeof buf, "tau-scaled, tau=%.2f (ECE %.3f)", tau, eval::ece(cal));
  pl.legend(1, buf, kBlue);
  return pl.save(file);
}

bool plot_risk_coverage(const std::vector<double>& d2_cc, const std::vector<int>& correct, const fs::path& file) {
  const auto curve = eval::risk_coverage_curve(d2_cc, correct);
  double ymax = 0.05;
  for (const auto& p : curve) ymax = std::max(ymax, p.risk);
  Plot pl("Risk-coverage (ranked by class-conditional D2, test, best seed)", "coverage", "risk (error rate)", 0, 1, 0,
          std::min(1.0, ymax * 1.1));
  std::vector<double> xs, ys;
  for (const auto& p : curve) {
    xs.push_back(p.coverage);
    ys.push_back(p.risk);
  }
  pl.line(xs, ys, kBlue);
  const double full = curve.empty() ? 0 : curve.back().risk;
  pl.line({0, 1}, {full, full}, kGray, 1);
  pl.legend(0, "selective risk", kBlue);
  pl.legend(1, "risk at full coverage", kGray);
  return pl.save(file);
}

bool plot_roc(const std::vector<double>& p_cal, const std::vector<int>& y, const std::vector<float>& bayes,
              const fs::path& file) {
  Plot pl("ROC (test, best seed)", "false positive rate", "true positive rate");
  pl.line({0, 1}, {0, 1}, kGray, 1);
  const auto roc = eval::roc_curve(p_cal, y);
  pl.line(roc.fpr, roc.tpr, kBlue);
  char buf[64];
  std::snprintf(buf, sizeof buf, "model (AUC %.3f)", eval::auc_roc(p_cal, y));
  pl.legend(0, buf, kBlue);
  if (!bayes.empty()) {
    const std::vector<double> b(bayes.begin(), bayes.end());
    const auto rb = eval::roc_curve(b, y);
    pl.line(rb.fpr, rb.tpr, kGreen);
    std::snprintf(buf, sizeof buf, "Bayes posterior (AUC %.3f)", eval::auc_roc(b, y));
    pl.legend(1, buf, kGreen);
  }
  return pl.save(file);
}

bool plot_attention(const float* a, const std::string& title, const fs::path& file) {
  cv::Mat img(520, 520, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::putText(img, title, {20, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {0, 0, 0}, 1, cv::LINE_AA);
  const char* names[4] = {"att", "pos", "sit", "int"};
  const int x0 = 80, y0 = 70, cell = 100;
  cv::Mat v(1, 1, CV_8UC1), c;
  for (int r = 0; r < 4; ++r) {
    for (int k = 0; k < 4; ++k) {
      const float w = a[r * 4 + k];
      v.at<uint8_t>(0, 0) = static_cast<uint8_t>(std::lround(std::clamp(w, 0.0f, 1.0f) * 255));
      cv::applyColorMap(v, c, cv::COLORMAP_VIRIDIS);
      const cv::Vec3b col = c.at<cv::Vec3b>(0, 0);
      const cv::Rect rect(x0 + k * cell, y0 + r * cell, cell, cell);
      cv::rectangle(img, rect, cv::Scalar(col[0], col[1], col[2]), cv::FILLED);
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.2f", w);
      cv::putText(img, buf, rect.tl() + cv::Point(28, 56), cv::FONT_HERSHEY_SIMPLEX, 0.6,
                  w > 0.5f ? cv::Scalar(0, 0, 0) : cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
    }
    cv::putText(img, names[r], {x0 - 45, y0 + r * cell + 56}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1, cv::LINE_AA);
    cv::putText(img, names[r], {x0 + r * cell + 35, y0 + 4 * cell + 25}, cv::FONT_HERSHEY_SIMPLEX, 0.6, {0, 0, 0}, 1,
                cv::LINE_AA);
  }
  cv::putText(img, "rows: query token, columns: key token (head-averaged)", {40, 510}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              {0, 0, 0}, 1, cv::LINE_AA);
  return cv::imwrite(file.string(), img);
}

}  // namespace curbside::train
