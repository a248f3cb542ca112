// curbside-viz: what the model saw and how it weighed it, for one pedestrian window. Draws a
// schematic of the scene at the last observed frame (every PSI box; the target's 15-frame track),
// the 4x4 cross-stream attention heatmap (rows attend to columns: att, pos, sit, int), p_cal, the
// decision, KL and D2, to a PNG. Runs the engine in-process on features from the bundle's extractor.
//   curbside-viz --model BUNDLE --data TREE [--video video_0001] [--track 3] [--frame 120] --out fig.png
#include <CLI/CLI.hpp>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "clients/frame_builder.hpp"
#include "clients/replay_plan.hpp"
#include "data/psi_reader.hpp"
#include "model/model.hpp"
#include "model/workspace.hpp"

namespace {

using namespace curbside;

cv::Scalar heat(float v) {  // 0 -> dark blue, 1 -> yellow (a short viridis-like ramp)
  v = std::min(1.0f, std::max(0.0f, v));
  const float r = 255.0f * std::min(1.0f, 2.0f * v), g = 255.0f * std::min(1.0f, 0.2f + v), b = 255.0f * (1.0f - v) * 0.6f;
  return cv::Scalar(b, g, r);
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale = 0.55, cv::Scalar c = {20, 20, 20}, int th = 1) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, c, th, cv::LINE_AA);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-viz: scene schematic + cross-stream attention + uncertainty for one window, to PNG"};
  std::string model_dir, data_root, video, out;
  int track = -1, frame = -1;
  app.add_option("--model", model_dir, "model bundle")->required();
  app.add_option("--data", data_root, "PSI-format tree")->required();
  app.add_option("--video", video, "video name (default: the first with a window)");
  app.add_option("--track", track, "PSI track number (default: the first window's)");
  app.add_option("--frame", frame, "last observed frame id (default: the track's first window)");
  app.add_option("--out", out, "output PNG")->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-viz: %s (see --help)\n", e.what());
    return 2;
  }
  auto fail = [](const Status& s) { std::fprintf(stderr, "curbside-viz: %s\n", s.to_string().c_str()); return 1; };
  auto bundle = load_bundle(model_dir);
  if (!bundle) return fail(bundle.status());
  auto builder = client::FrameBuilder::from_bundle(*bundle);
  if (!builder) return fail(builder.status());
  auto model = Model::from_bundle(*bundle);
  if (!model) return fail(model.status());
  auto ds = data::read_psi_tree(data_root);
  if (!ds) return fail(ds.status());

  const data::SampleWindow* pick = nullptr;
  for (const auto& w : ds->windows) {
    const auto& v = ds->videos[static_cast<size_t>(w.video)];
    if (!video.empty() && v.name != video) continue;
    if (track >= 0 && client::replay_track_id(*ds, w) != static_cast<uint32_t>(track)) continue;
    const int last = v.segments[static_cast<size_t>(w.segment)].frame_ids[static_cast<size_t>(w.start + data::kObservedFrames - 1)];
    if (frame >= 0 && last != frame) continue;
    pick = &w;
    break;
  }
  if (pick == nullptr) {
    return fail(not_found(data_root + ": no window for video '" + video + "' track " + std::to_string(track) +
                          " frame " + std::to_string(frame)));
  }
  const data::WindowView wv(*ds, *pick);
  builder->begin(0, 0, 0);
  if (auto s = builder->add(client::replay_track_id(*ds, *pick), wv, builder->extractor().prepare(wv.video())); !s.ok()) return fail(s);
  const auto& p = builder->frame().pedestrians()[0];
  RawSample rs{p.attention().data(), static_cast<int>(p.attention().size()), p.positional().data(),
               static_cast<int>(p.positional().size()), p.situational().data(), static_cast<int>(p.situational().size())};
  auto ws = Workspace::create(**model, 1);
  if (!ws) return fail(ws.status());
  PedestrianOutput o;
  if ((*model)->infer(&rs, 1, *ws, &o) != ErrorCode::ok || o.status != ErrorCode::ok) {
    return fail(internal_error("engine refused the window: " + describe(o.error)));
  }

  // Canvas: scene (640x360) left, heatmap right, numbers below.
  cv::Mat img(590, 1040, CV_8UC3, cv::Scalar(250, 250, 250));
  const double k = 0.5;
  cv::Rect scene(10, 40, 640, 360);
  cv::rectangle(img, scene, cv::Scalar(215, 215, 215), cv::FILLED);
  cv::line(img, {scene.x + 320, scene.y}, {scene.x + 320, scene.y + 360}, cv::Scalar(160, 160, 160), 1);
  auto to_px = [&](float x, float y) { return cv::Point(scene.x + static_cast<int>(x * k), scene.y + static_cast<int>(y * k)); };
  const auto& last_frame = wv.frame(data::kObservedFrames - 1);
  for (const auto& u : last_frame.objects) {
    const bool target = u.type == data::ObjectType::pedestrian && u.track_id == wv.segment().track_id;
    if (target) continue;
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
  text(img, wv.video().name + "  " + wv.segment().name + "  frames " + std::to_string(wv.frame_id(0)) + "-" +
                std::to_string(wv.frame_id(data::kObservedFrames - 1)),
       {10, 28}, 0.6, {20, 20, 20}, 1);
  text(img, "red: target + 15-frame foot track; orange: pedestrians; blue: vehicles; grey line: image midline",
       {10, 420}, 0.45);

  // Heatmap.
  const char* names[4] = {"att", "pos", "sit", "int"};
  const int hx = 730, hy = 80, cell = 64;
  text(img, "cross-stream attention", {hx - 40, 28}, 0.55);
  text(img, "(row attends to column; colour spans min..max)", {hx - 40, 48}, 0.4);
  float amin = 1, amax = 0;
  for (auto& row : o.attention) for (float v : row) { amax = std::max(amax, v); amin = std::min(amin, v); }
  const float span = amax > amin ? amax - amin : 1.0f;
  for (int r = 0; r < 4; ++r) {
    text(img, names[r], {hx - 40, hy + r * cell + 38}, 0.55);
    text(img, names[r], {hx + r * cell + 18, hy - 8}, 0.55);
    for (int c = 0; c < 4; ++c) {
      const float v = o.attention[r][c];
      cv::Rect cr(hx + c * cell, hy + r * cell, cell - 2, cell - 2);
      cv::rectangle(img, cr, heat((v - amin) / span), cv::FILLED);
      char buf[16];
      std::snprintf(buf, sizeof buf, "%.2f", static_cast<double>(v));
      text(img, buf, {cr.x + 10, cr.y + 38}, 0.5, (v - amin) / span > 0.6f ? cv::Scalar(20, 20, 20) : cv::Scalar(255, 255, 255));
    }
  }

  // Numbers and a p_cal bar.
  const auto& cal = bundle->config.calibration;
  const char* decision = o.abstain ? "ABSTAIN (out of distribution)" : o.crossing ? "CROSS" : "NO_CROSS";
  char line[256];
  int y = 470;
  std::snprintf(line, sizeof line, "p_cal %.3f  (p_raw %.3f, tau %.2f, threshold %.2f)  decision %s",
                static_cast<double>(o.p_cal), static_cast<double>(o.p_raw), static_cast<double>(cal.tau),
                static_cast<double>(cal.threshold), decision);
  text(img, line, {10, y}, 0.6, {20, 20, 20}, 1);
  cv::rectangle(img, cv::Rect(10, y + 12, 400, 16), cv::Scalar(220, 220, 220), cv::FILLED);
  cv::rectangle(img, cv::Rect(10, y + 12, static_cast<int>(400 * o.p_cal), 16), cv::Scalar(0, 0, 210), cv::FILLED);
  cv::line(img, {10 + static_cast<int>(400 * cal.threshold), y + 8}, {10 + static_cast<int>(400 * cal.threshold), y + 32},
           cv::Scalar(0, 0, 0), 2);
  std::snprintf(line, sizeof line, "KL %.3f (score %.3f)   D2 %.2f   class-conditional D2 %.2f  (abstain above %.2f)",
                static_cast<double>(o.kl), static_cast<double>(o.kl_score), static_cast<double>(o.d2),
                static_cast<double>(o.d2_cc), static_cast<double>(cal.abstain_threshold));
  text(img, line, {10, y + 60}, 0.55);
  text(img, "label at f15: " + std::to_string(pick->label) + " (soft " + std::to_string(pick->soft_label).substr(0, 4) + ")",
       {10, y + 90}, 0.55);
  if (!cv::imwrite(out, img)) return fail(not_found(out + ": cannot write the PNG"));
  std::printf("wrote %s (%s %s frame %d): p_cal %.3f %s\n", out.c_str(), wv.video().name.c_str(), wv.segment().name.c_str(),
              wv.frame_id(data::kObservedFrames - 1), static_cast<double>(o.p_cal), decision);
  return 0;
}
