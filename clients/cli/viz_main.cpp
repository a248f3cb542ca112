// curbside-viz: what the model saw and how it weighed it (clients/window_figure.hpp), for one
// pedestrian window to a PNG, or for every window of that pedestrian's track to an MP4. Runs the
// engine in-process on features from the bundle's extractor; draws the real frame image under the
// boxes when PSI frames exist (FRAMES/VIDEO/NNN.jpg), a schematic otherwise.
//   curbside-viz --model BUNDLE --data TREE [--video video_0001] [--track 3] [--frame 120] --out fig.png
//   curbside-viz --model BUNDLE --data TREE --track 3 --mp4 track3.mp4 [--fps 10] [--frames DIR]
#include <CLI/CLI.hpp>

#include <sys/stat.h>

#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "curbside/clients/frame_builder.hpp"
#include "curbside/clients/replay_plan.hpp"
#include "curbside/clients/window_figure.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/workspace.hpp"

namespace {

using namespace curbside;

bool is_dir(const std::string& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-viz: scene + cross-stream attention + uncertainty for one window (PNG) or a track (MP4)"};
  std::string model_dir, data_root, video, out, mp4, frames_dir;
  int track = -1, frame = -1;
  double fps = 10;
  app.add_option("--model", model_dir, "model bundle")->required();
  app.add_option("--data", data_root, "PSI-format tree")->required();
  app.add_option("--video", video, "video name (default: the first with a window)");
  app.add_option("--track", track, "PSI track number (default: the first window's)");
  app.add_option("--frame", frame, "last observed frame id (default: the track's first window)");
  app.add_option("--out", out, "output PNG of the chosen window");
  app.add_option("--mp4", mp4, "output MP4: every window of the chosen window's track, in order");
  app.add_option("--fps", fps, "MP4 frame rate (one video frame per window)")->check(CLI::Range(0.1, 120.0));
  app.add_option("--frames", frames_dir,
                 "PSI frame images FRAMES/VIDEO/NNN.jpg (default: TREE/frames or TREE/../frames)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-viz: %s (see --help)\n", e.what());
    return 2;
  }
  if (out.empty() && mp4.empty()) {
    std::fprintf(stderr, "curbside-viz: --out or --mp4 is required (see --help)\n");
    return 2;
  }
  auto fail = [](const Status& s) {
    std::fprintf(stderr, "curbside-viz: %s\n", s.to_string().c_str());
    return 1;
  };
  if (frames_dir.empty()) {
    if (is_dir(data_root + "/frames"))
      frames_dir = data_root + "/frames";
    else if (is_dir(data_root + "/../frames"))
      frames_dir = data_root + "/../frames";
  } else if (!is_dir(frames_dir)) {
    return fail(not_found("--frames " + frames_dir + ": not a directory"));
  }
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
    const int last =
        v.segments[static_cast<size_t>(w.segment)].frame_ids[static_cast<size_t>(w.start + data::kObservedFrames - 1)];
    if (frame >= 0 && last != frame) continue;
    pick = &w;
    break;
  }
  if (pick == nullptr) {
    return fail(not_found(data_root + ": no window for video '" + video + "' track " + std::to_string(track) +
                          " frame " + std::to_string(frame)));
  }
  auto ws = Workspace::create(**model, 1);
  if (!ws) return fail(ws.status());
  // Runs the engine on one window and draws it (with the frame image if there is one).
  struct Rendered {
    cv::Mat image;
    PedestrianOutput output;
    bool frame_image = false;
  };
  auto render = [&](const data::SampleWindow& w) -> Result<Rendered> {
    const data::WindowView wv(*ds, w);
    builder->begin(0, 0, 0);
    CURBSIDE_RETURN_IF_ERROR(
        builder->add(client::replay_track_id(*ds, w), wv, builder->extractor().prepare(wv.video())));
    const auto& p = builder->frame().pedestrians()[0];
    RawSample rs{p.attention().data(),   static_cast<int>(p.attention().size()),
                 p.positional().data(),  static_cast<int>(p.positional().size()),
                 p.situational().data(), static_cast<int>(p.situational().size())};
    Rendered r;
    if ((*model)->infer(&rs, 1, *ws, &r.output) != ErrorCode::ok || r.output.status != ErrorCode::ok) {
      return internal_error("engine refused the window: " + describe(r.output.error));
    }
    cv::Mat frame_image;
    if (!frames_dir.empty()) {
      frame_image =
          cv::imread(client::psi_frame_image_path(frames_dir, wv.video().name, wv.frame_id(data::kObservedFrames - 1)));
    }
    r.frame_image = !frame_image.empty();
    r.image = client::draw_window_figure(
        {wv, r.output, bundle->config.calibration, w, r.frame_image ? &frame_image : nullptr});
    return r;
  };
  const data::WindowView wv(*ds, *pick);
  const char* decision = nullptr;
  auto describe_decision = [](const PedestrianOutput& o) {
    return o.abstain ? "ABSTAIN" : o.crossing ? "CROSS" : "NO_CROSS";
  };

  if (!out.empty()) {
    auto r = render(*pick);
    if (!r) return fail(r.status());
    if (!cv::imwrite(out, r->image)) return fail(not_found(out + ": cannot write the PNG"));
    decision = describe_decision(r->output);
    std::printf("wrote %s (%s %s frame %d, %s): p_cal %.3f %s\n", out.c_str(), wv.video().name.c_str(),
                wv.segment().name.c_str(), wv.frame_id(data::kObservedFrames - 1),
                r->frame_image ? "frame image" : "schematic", static_cast<double>(r->output.p_cal), decision);
  }
  if (!mp4.empty()) {
    cv::VideoWriter writer(mp4, cv::VideoWriter::fourcc('m', 'p', '4', 'v'), fps,
                           cv::Size(client::kFigureWidth, client::kFigureHeight));
    if (!writer.isOpened()) return fail(not_found(mp4 + ": cannot open an MP4 writer (mp4v) for it"));
    int written = 0, with_images = 0;
    for (const auto& w : ds->windows) {
      if (w.video != pick->video || w.segment != pick->segment) continue;  // same pedestrian track, in order
      auto r = render(w);
      if (!r) return fail(r.status());
      writer.write(r->image);
      ++written;
      with_images += r->frame_image ? 1 : 0;
    }
    writer.release();
    std::printf("wrote %s (%s %s): %d windows at %.1f fps, %d with frame images\n", mp4.c_str(),
                wv.video().name.c_str(), wv.segment().name.c_str(), written, fps, with_images);
  }
  return 0;
}
