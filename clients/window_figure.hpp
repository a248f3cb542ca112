// WindowFigure: one picture of what the model saw for a pedestrian window and how it weighed it —
// the scene at the last observed frame (the real frame image underneath when given, else a grey
// schematic; every PSI box; the target's 15-frame foot track), the 4x4 cross-stream attention
// heatmap, p_cal against the threshold, the decision, KL and D². curbside-viz writes it as a PNG,
// or one per window of a track as an MP4.
//   cv::Mat img = draw_window_figure({view, output, calibration, window, &frame_image_or_null});
// Thread safety: pure function.
#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "curbside/data/psi_sample.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/model_config.hpp"

namespace curbside::client {

struct WindowFigureInputs {
  const data::WindowView& view;
  const PedestrianOutput& output;
  const Calibration& calibration;
  const data::SampleWindow& window;
  const cv::Mat* frame_image = nullptr;  // BGR image of the last observed frame, any size; null: schematic
};

constexpr int kFigureWidth = 1040;
constexpr int kFigureHeight = 590;

cv::Mat draw_window_figure(const WindowFigureInputs& in);

// Where PSI keeps frame images: FRAMES_DIR/VIDEO/NNN.jpg, the frame id zero-padded to 3 digits
// (../shared/psi/FORMAT.md, "Frame images").
std::string psi_frame_image_path(const std::string& frames_dir, const std::string& video, int frame_id);

}  // namespace curbside::client
