// curbside-load's numbers agree with the service's own status counters over the same interval
// (light load: nothing lost, shed or expired, so every count must match exactly).
#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <sys/stat.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "tests/clients/clients_harness.hpp"

namespace curbside::testing {
namespace {

std::map<std::string, std::string> read_csv_row(const std::string& path) {
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  std::map<std::string, std::string> out;
  std::istringstream h(header), r(row);
  std::string k, v;
  while (std::getline(h, k, ',') && std::getline(r, v, ',')) out[k] = v;
  return out;
}

TEST(ClientsLoad, CountsMatchTheServiceStatusCounters) {
  const auto& f = fixtures();
  auto service = start_service(f.bundle, {"--deadline-ms", "0"});
  ASSERT_TRUE(service);
  const std::string csv = f.dir + "/load.csv";
  std::string out;
  ASSERT_EQ(run_tool({build_binary("curbside-load"), "--model", f.bundle, "--vehicles", "3", "--pedestrians", "4",
                      "--rate-hz", "20", "--duration-s", "2", "--csv", csv, "--service-pid", std::to_string(service->pid())},
                     &out),
            0)
      << out;
  auto row = read_csv_row(csv);
  ASSERT_FALSE(row.empty()) << out;
  const long sent = std::stol(row["sent"]);
  EXPECT_EQ(sent, 3 * 40);  // 3 vehicles x 20 Hz x 2 s
  EXPECT_EQ(row["schedule"], "spread");  // the default: vehicles at phases 0, 1/3, 2/3 of a period
  EXPECT_EQ(row["answers"], row["sent"]) << out;
  EXPECT_EQ(row["lost"], "0");
  EXPECT_EQ(row["ok"], row["sent"]);
  EXPECT_EQ(std::stol(row["svc_received"]), sent) << out;
  EXPECT_EQ(std::stol(row["svc_answered"]), sent) << out;
  EXPECT_EQ(row["svc_expired"], row["expired"]);
  EXPECT_EQ(row["svc_shed"], row["overloaded"]);
  EXPECT_EQ(row["svc_skipped"], "0");
  EXPECT_GT(std::stod(row["p99_us"]), 0.0);
  EXPECT_GE(std::stod(row["p99_us"]), std::stod(row["p50_us"]));
  EXPECT_GE(std::stod(row["service_cpu_pct"]), 0.0);  // read from /proc/<pid>/stat
  service->send_signal(SIGTERM);
  EXPECT_EQ(service->wait_for_exit(std::chrono::seconds(20)), 0);
}

}  // namespace
}  // namespace curbside::testing

namespace curbside::testing {
namespace {

// curbside-viz reads the whole tree and renders; under ThreadSanitizer beside a 2-core training
// run the MP4 case took over run_tool's default 60 s (2026-12-18), so the renders get 180 s.
constexpr int kVizTimeoutS = 180;

// curbside-viz renders a window of the same tree with the same bundle to a readable PNG.
TEST(ClientsLoad, VizWritesAPngOfAWindow) {
  const auto& f = fixtures();
  const std::string png = f.dir + "/window.png";
  std::string out;
  ASSERT_EQ(run_tool({build_binary("curbside-viz"), "--model", f.bundle, "--data", f.tree, "--out", png}, &out, kVizTimeoutS), 0) << out;
  EXPECT_NE(out.find("wrote " + png), std::string::npos) << out;
  std::ifstream in(png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_EQ(run_tool({build_binary("curbside-viz"), "--model", f.bundle, "--data", f.tree, "--video", "video_9999", "--out", png},
                     &out),
            1);
  EXPECT_NE(out.find("no window for video 'video_9999'"), std::string::npos) << out;
}

// With PSI frame images present (FRAMES/VIDEO/NNN.jpg) the scene is drawn on the frame image; a
// track renders to an MP4 with one video frame per window, readable back with the same size.
TEST(ClientsLoad, VizDrawsOnFrameImagesAndWritesAnMp4OfTheTrack) {
  const auto& f = fixtures();
  const std::string frames = f.dir + "/frames";
  ::mkdir(frames.c_str(), 0755);
  ::mkdir((frames + "/video_0001").c_str(), 0755);
  const cv::Mat green(180, 320, CV_8UC3, cv::Scalar(0, 200, 0));  // BGR; any size is scaled to the panel
  for (int id = 0; id < 120; ++id) {  // covers the first windows of the tiny tree, not all of them
    char name[16];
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
