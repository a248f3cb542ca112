// curbside-viz on the clients' fixture tree: a PNG of one window, drawing on PSI frame images,
// an MP4 of a track, and its errors. Built only with CURBSIDE_BUILD_VIZ (OpenCV).
#include <cctype>
#include <cstdlib>
#include <fstream>

#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "tests/clients/clients_harness.hpp"

namespace curbside::testing {
namespace {

// curbside-viz reads the whole tree and renders; under ThreadSanitizer beside a 2-core training
// run the MP4 case took over run_tool's default 60 s (2026-12-18), so the renders get 180 s.
constexpr int kVizTimeoutS = 180;

// curbside-viz renders a window of the same tree with the same bundle to a readable PNG.
TEST(ClientsViz, WritesAPngOfAWindow) {
  const auto& f = fixtures();
  const std::string png = f.dir + "/window.png";
  std::string out;
  ASSERT_EQ(
      run_tool({build_binary("curbside-viz"), "--model", f.bundle, "--data", f.tree, "--out", png}, &out, kVizTimeoutS),
      0)
      << out;
  EXPECT_NE(out.find("wrote " + png), std::string::npos) << out;
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_EQ(run_tool({build_binary("curbside-viz"), "--model", f.bundle, "--data", f.tree, "--video", "video_9999",
                      "--out", png},
                     &out),
            1);
  EXPECT_NE(out.find("no window for video 'video_9999'"), std::string::npos) << out;
}

// With PSI frame images present (FRAMES/VIDEO/NNN.jpg) the scene is drawn on the frame image; a
// track renders to an MP4 with one video frame per window, readable back with the same size.
TEST(ClientsViz, DrawsOnFrameImagesAndWritesAnMp4OfTheTrack) {
  const auto& f = fixtures();
  const std::string frames = f.dir + "/frames";
  ::mkdir(frames.c_str(), 0755);
  ::mkdir((frames + "/video_0001").c_str(), 0755);
  const cv::Mat green(180, 320, CV_8UC3, cv::Scalar(0, 200, 0));  // BGR; any size is scaled to the panel
  for (int id = 0; id < 120; ++id) {  // covers the first windows of the tiny tree, not all of them
    char name[32];
    std::snprintf(name, sizeof name, "/%03d.jpg", id);
    ASSERT_TRUE(cv::imwrite(frames + "/video_0001" + name, green));
  }
  const std::string png = f.dir + "/window_on_image.png";
  std::string out;
  ASSERT_EQ(run_tool({build_binary("curbside-viz"), "--model", f.bundle, "--data", f.tree, "--video", "video_0001",
                      "--frames", frames, "--out", png},
                     &out, kVizTimeoutS),
            0)
      << out;
  EXPECT_NE(out.find("frame image"), std::string::npos) << out;
  const cv::Mat img = cv::imread(png);
  ASSERT_FALSE(img.empty());
  const cv::Vec3b corner = img.at<cv::Vec3b>(45, 15);  // inside the scene panel, clear of the boxes
  EXPECT_GT(corner[1], 150) << "scene is not the frame image: " << corner;
  EXPECT_LT(corner[2], 80) << corner;

  const std::string mp4 = f.dir + "/track.mp4";
  ASSERT_EQ(run_tool({build_binary("curbside-viz"), "--model", f.bundle, "--data", f.tree, "--video", "video_0001",
                      "--frames", frames, "--mp4", mp4, "--fps", "5"},
                     &out, kVizTimeoutS),
            0)
      << out;
  // "...): N windows at F fps, M with frame images"
  const auto at = out.find(" windows at ");
  ASSERT_NE(at, std::string::npos) << out;
  auto start = at;
  while (start > 0 && std::isdigit(static_cast<unsigned char>(out[start - 1]))) --start;
  const int windows = std::atoi(out.c_str() + start);
  const auto comma = out.find(", ", at);
  ASSERT_NE(comma, std::string::npos) << out;
  const int with_images = std::atoi(out.c_str() + comma + 2);
  EXPECT_GT(windows, 1);
  EXPECT_GE(with_images, 1);
  EXPECT_LT(with_images, windows + 1);
  cv::VideoCapture cap(mp4);
  ASSERT_TRUE(cap.isOpened()) << mp4;
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), 1040);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)), 590);
  int decoded = 0;
  for (cv::Mat frame; cap.read(frame);) ++decoded;
  EXPECT_EQ(decoded, windows);

  EXPECT_EQ(run_tool({build_binary("curbside-viz"), "--model", f.bundle, "--data", f.tree}, &out), 2);
  EXPECT_NE(out.find("--out or --mp4 is required"), std::string::npos) << out;
  EXPECT_EQ(run_tool({build_binary("curbside-viz"), "--model", f.bundle, "--data", f.tree, "--frames", f.dir + "/nope",
                      "--out", png},
                     &out),
            1);
  EXPECT_NE(out.find("--frames " + f.dir + "/nope: not a directory"), std::string::npos) << out;
}

}  // namespace
}  // namespace curbside::testing
