#include "curbside/clients/window_figure.hpp"

#include <algorithm>
#include <cstdio>

#include <opencv2/imgproc.hpp>

namespace curbside::client {
namespace {

cv::Scalar heat(float v) {  // 0 -> dark blue, 1 -> yellow (a short viridis-like ramp)
  v = std::min(1.0f, std::max(0.0f, v));
  const float r = 255.0f * std::min(1.0f, 2.0f * v), g = 255.0f * std::min(1.0f, 0.2f + v),
              b = 255.0f * (1.0f - v) * 0.6f;
  return cv::Scalar(b, g, r);
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.55, cv::Scalar c = {20, 20, 20},
          int th = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, th, cv::LINE_AA);
}

// PSI frames are 1280x720; the scene panel shows them at half size.
constexpr double kSceneScale = 0.5;
const cv::Rect kScene(10, 40, 640, 360);

void draw_scene(cv::Mat& img, const WindowFigureInputs& in) {
  const data::WindowView& wv = in.view;
  if (in.frame_image && !in.frame_image->empty()) {
    cv::Mat scaled;
    cv::resize(*in.frame_image, scaled, kScene.size(), 0, 0, cv::INTER_AREA);
    scaled.copyTo(img(kScene));
  } else {
    cv::rectangle(img, kScene, cv::Scalar(215, 215, 215), cv::FILLED);
    cv::line(img, {kScene.x + 320, kScene.y}, {kScene.x + 320, kScene.y + 360}, cv::Scalar(160, 160, 160), 1);
  }
  auto to_px = [](float x, float y) {
    return cv::Point(kScene.x + static_cast<int>(x * kSceneScale), kScene.y + static_cast<int>(y * kSceneScale));
  };
  const auto& last_frame = wv.frame(data::kObservedFrames - 1);
  for (const auto& u : last_frame.objects) {
    if (u.type == data::ObjectType::pedestrian && u.track_id == wv.segment().track_id) continue;  // drawn last
    const cv::Scalar c = u.type == data::ObjectType::pedestrian ? cv::Scalar(40, 140, 255)
                         : data::is_vehicle(u.type)             ? cv::Scalar(200, 110, 30)
                                                                : cv::Scalar(120, 120, 120);
    cv::rectangle(img, to_px(u.box.x1, u.box.y1), to_px(u.box.x2, u.box.y2), c, 2);
  }
  for (int t = 0; t + 1 < data::kObservedFrames; ++t) {
    const auto& a = wv.box(t);
    const auto& b = wv.box(t + 1);
    cv::line(img, to_px(a.cx(), a.y2), to_px(b.cx(), b.y2), cv::Scalar(0, 0, 200), 2, cv::LINE_AA);
  }
  const auto& tb = wv.box(data::kObservedFrames - 1);
  cv::rectangle(img, to_px(tb.x1, tb.y1), to_px(tb.x2, tb.y2), cv::Scalar(0, 0, 230), 3);
  text(img,
       wv.video().name + "  " + wv.segment().name + "  frames " + std::to_string(wv.frame_id(0)) + "-" +
           std::to_string(wv.frame_id(data::kObservedFrames - 1)) +
           (in.frame_image ? "  (frame image)" : "  (schematic)"),
       {10, 28}, 0.6, {20, 20, 20}, 1);
  text(img, "red: target + 15-frame foot track; orange: pedestrians; blue: vehicles; grey: other objects", {10, 420},
       0.45);
}

void draw_attention(cv::Mat& img, const PedestrianOutput& o) {
  const char* names[4] = {"att", "pos", "sit", "int"};
  const int hx = 730, hy = 80, cell = 64;
  text(img, "cross-stream attention", {hx - 40, 28}, 0.55);
  text(img, "(row attends to column; colour spans min..max)", {hx - 40, 48}, 0.4);
  float amin = 1, amax = 0;
  for (const auto& row : o.attention) {
    for (float v : row) {
      amax = std::max(amax, v);
      amin = std::min(amin, v);
    }
  }
  const float span = amax > amin ? amax - amin : 1.0f;
  for (int r = 0; r < 4; ++r) {
    text(img, names[r], {hx - 40, hy + r * cell + 38}, 0.55);
    text(img, names[r], {hx + r * cell + 18, hy - 8}, 0.55);
    for (int c = 0; c < 4; ++c) {
      const float v = o.attention[r][c];
      const cv::Rect cr(hx + c * cell, hy + r * cell, cell - 2, cell - 2);
      cv::rectangle(img, cr, heat((v - amin) / span), cv::FILLED);
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.2f", static_cast<double>(v));
      text(img, buf, {cr.x + 10, cr.y + 38}, 0.5,
           (v - amin) / span > 0.6f ? cv::Scalar(20, 20, 20) : cv::Scalar(255, 255, 255));
    }
  }
}

void draw_numbers(cv::Mat& img, const WindowFigureInputs& in) {
  const PedestrianOutput& o = in.output;
  const Calibration& cal = in.calibration;
  const char* decision = o.reason == AbstainReason::ambiguous ? "ABSTAIN (ambiguous)"
                         : o.abstain                          ? "ABSTAIN (out of distribution)"
                         : o.crossing                         ? "CROSS"
                                                              : "NO_CROSS";
  char line[256];
  const int y = 470;
  std::snprintf(line, sizeof line, "p_cal %.3f  (p_raw %.3f, tau %.2f, threshold %.2f)  decision %s",
                static_cast<double>(o.p_cal), static_cast<double>(o.p_raw), static_cast<double>(cal.tau),
                static_cast<double>(cal.threshold), decision);
  text(img, line, {10, y}, 0.6, {20, 20, 20}, 1);
  cv::rectangle(img, cv::Rect(10, y + 12, 400, 16), cv::Scalar(220, 220, 220), cv::FILLED);
  cv::rectangle(img, cv::Rect(10, y + 12, static_cast<int>(400 * o.p_cal), 16), cv::Scalar(0, 0, 210), cv::FILLED);
  const int tx = 10 + static_cast<int>(400 * cal.threshold);
  cv::line(img, {tx, y + 8}, {tx, y + 32}, cv::Scalar(0, 0, 0), 2);
  std::snprintf(line, sizeof line,
                "KL %.3f (pct %.3f)   D2 %.2f (pct %.3f)   class-conditional D2 %.2f (pct %.3f, abstain above %.2f)",
                static_cast<double>(o.kl), static_cast<double>(o.kl_percentile), static_cast<double>(o.d2),
                static_cast<double>(o.d2_percentile), static_cast<double>(o.d2_cc),
                static_cast<double>(o.d2_cc_percentile), static_cast<double>(cal.abstain_threshold));
  text(img, line, {10, y + 60}, 0.55);
  std::snprintf(line, sizeof line, "label at f15: %d (soft %.2f)", in.window.label,
                static_cast<double>(in.window.soft_label));
  text(img, line, {10, y + 90}, 0.55);
}

}  // namespace

cv::Mat draw_window_figure(const WindowFigureInputs& in) {
  cv::Mat img(kFigureHeight, kFigureWidth, CV_8UC3, cv::Scalar(250, 250, 250));
  draw_scene(img, in);
  draw_attention(img, in.output);
  draw_numbers(img, in);
  return img;
}

std::string psi_frame_image_path(const std::string& frames_dir, const std::string& video, int frame_id) {
  char name[32];
  std::snprintf(name, sizeof name, "%03d.jpg", frame_id);
  return frames_dir + "/" + video + "/" + name;
}

}  // namespace curbside::client
