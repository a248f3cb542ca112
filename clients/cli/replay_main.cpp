// curbside-replay: replays a PSI-format tree (real or synthetic) as live vehicles. Features are
// computed with the bundle's extractor state; one frame per vehicle per tick at the dataset's
// 30 fps (x --speed, or --as-fast-as-possible). Progress on stderr, a summary on stdout.
// --observations sends every video frame's raw observations instead (curbside/observations,
// ObservationPublisher) and the service computes the features; no bundle is needed.
// --perception-only plays a vehicle without human annotators: no descriptions, no driving
// decisions (data/perception_only.hpp), in either mode.
//   curbside-replay --model BUNDLE --data TREE --vehicles 2 --speed 1 --duration-s 20
//   curbside-replay --observations --data TREE --vehicles 2
#include <unistd.h>
#include <CLI/CLI.hpp>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <thread>

#include "curbside/clients/client_participant.hpp"
#include "curbside/clients/feature_publisher.hpp"
#include "curbside/clients/frame_builder.hpp"
#include "curbside/clients/observation_publisher.hpp"
#include "curbside/clients/reader_match.hpp"
#include "curbside/clients/replay_manifest.hpp"
#include "curbside/clients/replay_plan.hpp"
#include "curbside/clients/subscription.hpp"
#include "curbside/data/perception_only.hpp"
#include "curbside/data/psi_observation_stream.hpp"
#include "curbside/data/psi_reader.hpp"
#include "curbside/dds/probe_frames.hpp"
#include "curbside/model/bundle.hpp"

namespace {

std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop = true; }

int fail(const curbside::Status& s) {
  std::fprintf(stderr, "curbside-replay: %s\n", s.to_string().c_str());
  return 1;
}

curbside::Result<curbside::data::Split> parse_split(const std::string& s) {
  using curbside::data::Split;
  if (s == "train") return Split::train;
  if (s == "val") return Split::val;
  if (s == "test") return Split::test;
  return curbside::invalid_argument("--split: unknown split '" + s + "' (train, val, test or all)");
}

void write_csv_header(std::ofstream& out, const curbside::FeatureSchema& schema) {
  out << "id";
  for (int s = 0; s < curbside::kNumRawStreams; ++s) {
    const auto stream = static_cast<curbside::Stream>(s);
    for (int i = 0; i < schema.dim(stream); ++i) out << ',' << schema.feature(stream, i).name;
  }
  out << '\n';
}

void write_csv_rows(std::ofstream& out, const curbside::msg::FeatureFrame& f) {
  char buf[32];
  for (const auto& p : f.pedestrians()) {
    out << f.vehicle_id() << ':' << f.frame_seq() << ':' << p.track_id();
    for (const auto* v : {&p.attention(), &p.positional(), &p.situational()}) {
      for (float x : *v) {
        std::snprintf(buf, sizeof buf, ",%.9g", static_cast<double>(x));
        out << buf;
      }
    }
    out << '\n';
  }
}

// Polls the services' statuses until every one that reports after `matched_ns` counts this
// writer (ReaderMatch), or the timeout passes.
bool wait_for_reader_match(curbside::client::StatusSubscriber::Handle& statuses, curbside::client::ReaderMatch& match,
                           uint64_t matched_ns, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::vector<curbside::msg::ServiceStatus> got;
  while (!match.done() && std::chrono::steady_clock::now() < deadline && !g_stop) {
    got.clear();
    statuses.poll(got, std::chrono::milliseconds(100));
    for (const auto& st : got) match.after(st, matched_ns);
  }
  return match.done();
}

struct Pacing {
  double speed = 1.0, duration_s = 0.0;
  bool afap = false, loop = false, quiet = false;
  long max_frames = 0;
};

// --observations: vehicle v plays videos v, v+N, ... (shared when there are fewer videos than
// vehicles), every frame, restamped with the clock; each new video starts 1000 frame indices
// after the last one, so the service sees a gap in every track (and evicts the old ones).
int replay_observations(const curbside::data::PsiDataset& ds, int vehicles, const Pacing& pace,
                        curbside::client::ObservationPublisher& pub, curbside::client::ReplayManifest& manifest) {
  using curbside::data::ObservationFrame;
  const int n_videos = static_cast<int>(ds.videos.size());
  struct Vehicle {
    std::vector<int> videos;
    size_t video = 0;
    int frame = 0;
    int64_t base = 0, last_stamp = 0;
    uint64_t seq = 0;
    std::unique_ptr<curbside::data::PsiObservationStream> stream;
  };
  std::vector<Vehicle> vs(static_cast<size_t>(vehicles));
  for (int v = 0; v < vehicles; ++v) {
    for (int i = v % n_videos; i < n_videos; i += vehicles) vs[static_cast<size_t>(v)].videos.push_back(i);
  }
  long frames = 0, pedestrians = 0, refused = 0, tick = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  const auto period = std::chrono::duration<double>(1.0 / (30.0 * pace.speed));
  bool done = false;
  while (!done && !g_stop) {
    done = true;
    for (size_t v = 0; v < vs.size() && !g_stop; ++v) {
      Vehicle& x = vs[v];
      if (!x.stream || x.frame >= x.stream->num_frames()) {
        if (x.stream) {
          x.base += x.stream->num_frames() + 1000;
          ++x.video;
        }
        if (x.video >= x.videos.size()) {
          if (!pace.loop) continue;
          x.video = 0;
        }
        x.stream =
            std::make_unique<curbside::data::PsiObservationStream>(ds.videos[static_cast<size_t>(x.videos[x.video])]);
        x.frame = 0;
      }
      done = false;
      ObservationFrame f = x.stream->frame(x.frame++);
      const int64_t video_frame = f.frame_index;
      f.frame_index += x.base;
      x.last_stamp = std::max(x.last_stamp + 1, static_cast<int64_t>(curbside::dds::now_ns()));
      f.stamp_ns = x.last_stamp;
      if (auto st = pub.publish(static_cast<uint32_t>(v), ++x.seq, f); !st.ok()) {
        ++refused;
        std::fprintf(stderr, "curbside-replay: vehicle %zu: %s\n", v, st.to_string().c_str());
        continue;
      }
      manifest.add(static_cast<uint32_t>(v), x.seq, ds.videos[static_cast<size_t>(x.videos[x.video])].name,
                   video_frame);
      ++frames;
      for (int i = 0; i < f.n_road_users; ++i)
        pedestrians += f.road_users[i].type == curbside::data::ObjectType::pedestrian;
      if (pace.max_frames > 0 && frames >= pace.max_frames) {
        done = true;
        break;
      }
    }
    ++tick;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    if (pace.duration_s > 0 && elapsed >= pace.duration_s) break;
    if (!pace.quiet && now - last_progress > std::chrono::seconds(1)) {
      last_progress = now;
      std::fprintf(stderr, "replay: %ld observations, %ld pedestrians, %d vehicles, %.0f s\n", frames, pedestrians,
                   vehicles, elapsed);
    }
    if (!pace.afap && !done) {
      std::this_thread::sleep_until(t0 +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * tick));
    }
  }
  if (!pub.wait_for_acknowledgments(std::chrono::milliseconds(5000))) {
    std::fprintf(stderr, "curbside-replay: not every observation was acknowledged within 5 s\n");
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("replay: %ld observations, %ld pedestrians, %d vehicles, %.1f s, %ld refused\n", frames, pedestrians,
              vehicles, elapsed, refused);
  return refused > 0 ? 1 : 0;
}

struct Network {
  std::string profile;
  int domain = -1;
  std::vector<std::string> partitions;
  double wait_match_s = 15.0;
};

int replay_observations_main(const std::string& data_root, const curbside::data::ReaderOptions& ro,
                             bool perception_only, int vehicles, const Pacing& pace, const Network& net,
                             const std::string& manifest_path) {
  auto ds = curbside::data::read_psi_tree(data_root, ro);
  if (!ds) return fail(ds.status());
  if (perception_only) curbside::data::drop_annotator_inputs(*ds);
  if (ds->videos.empty()) return fail(curbside::invalid_argument(data_root + ": no video in the selected splits"));
  auto participant =
      curbside::client::make_client_participant({"curbside-replay", net.profile, net.domain, net.partitions});
  if (!participant) return fail(participant.status());
  const auto wait_match = std::chrono::milliseconds(static_cast<long>(net.wait_match_s * 1000));
  auto statuses = curbside::client::StatusSubscriber::create(**participant);
  if (!statuses) return fail(statuses.status());
  curbside::client::ReaderMatch reader_match(curbside::client::ReaderMatch::Topic::observations);
  std::vector<curbside::msg::ServiceStatus> seen;
  (*statuses)->poll(seen, std::chrono::milliseconds(1500));
  for (const auto& st : seen) reader_match.before(st);
  auto pub = curbside::client::ObservationPublisher::create(**participant);
  if (!pub) return fail(pub.status());
  if (!(*pub)->wait_for_matched(1, wait_match)) {
    return fail(curbside::unavailable("no service matched curbside/observations within " +
                                      std::to_string(net.wait_match_s) + " s"));
  }
  if (!wait_for_reader_match(**statuses, reader_match, curbside::dds::now_ns(), wait_match)) {
    std::fprintf(stderr,
                 "curbside-replay: no status says the service's observations reader matched this writer "
                 "(waiting for: %s); the first observations may be lost\n",
                 reader_match.waiting_for().empty() ? "any status" : reader_match.waiting_for().c_str());
  }
  curbside::client::ReplayManifest manifest;
  if (!manifest_path.empty()) {
    if (auto s = manifest.open(manifest_path); !s.ok()) return fail(s);
  }
  const int rc = replay_observations(*ds, vehicles, pace, **pub, manifest);
  if (auto s = manifest.close(manifest_path); !s.ok()) return fail(s);
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"curbside-replay: replay a PSI-format tree as vehicles publishing curbside/features"};
  std::string model, data_root, split = "all", dump_csv, profile, manifest;
  int vehicles = 1, domain = -1;
  double speed = 1.0, duration_s = 0.0, wait_match_s = 15.0;
  bool afap = false, loop = false, quiet = false, observations = false, perception_only = false;
  long max_frames = 0;
  app.add_option("--model", model, "model bundle (extractor state and schema hash); not with --observations");
  app.add_flag("--observations", observations,
               "send raw per-frame observations (curbside/observations); the service computes the features");
  app.add_option("--data", data_root, "PSI-format tree (curbside-synth output or real PSI)")->required();
  app.add_flag("--perception-only", perception_only,
               "send no descriptions and no driving decisions (a vehicle without human annotators)");
  app.add_option("--split", split, "train, val, test or all");
  app.add_option("--vehicles", vehicles, "simulated vehicles; videos are mapped onto them round-robin")
      ->check(CLI::Range(1, 2048));
  app.add_option("--speed", speed, "playback speed: x times the dataset's 30 fps")->check(CLI::PositiveNumber);
  app.add_flag("--as-fast-as-possible", afap, "no pacing");
  app.add_flag("--loop", loop, "start over at the end of each vehicle's timeline");
  app.add_option("--max-frames", max_frames, "stop after this many frames in total (0: no limit)");
  app.add_option("--duration-s", duration_s, "stop after this many seconds (0: no limit)");
  app.add_option("--dump-csv", dump_csv, "also write every published pedestrian's raw features (curbside-infer input)");
  app.add_option("--manifest", manifest,
                 "with --observations: write vehicle,frame_seq,video,frame_index for every observation sent (CSV)");
  app.add_option("--wait-match-s", wait_match_s, "wait this long for a service to match before publishing");
  app.add_option("--profile", profile, "participant profile XML (default $CURBSIDE_DDS_PROFILE)");
  app.add_option("--domain", domain, "DDS domain (default $CURBSIDE_DDS_DOMAIN)");
  std::vector<std::string> partitions;
  app.add_option("--partition", partitions, "DDS partition of this client's shard (repeatable; default: none)");
  app.add_flag("--quiet", quiet, "no progress line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::fprintf(stderr, "curbside-replay: %s (see --help)\n", e.what());
    return 2;
  }
  if (!manifest.empty() && !observations)
    return std::fprintf(stderr, "curbside-replay: --manifest needs --observations (see --help)\n"), 2;
  curbside::data::ReaderOptions ro;
  if (split != "all") {
    auto s = parse_split(split);
    if (!s) return std::fprintf(stderr, "curbside-replay: %s (see --help)\n", s.status().message().c_str()), 2;
    ro.splits = {*s};
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (observations)
    return replay_observations_main(data_root, ro, perception_only, vehicles,
                                    {speed, duration_s, afap, loop, quiet, max_frames},
                                    {profile, domain, partitions, wait_match_s}, manifest);
  if (model.empty()) return std::fprintf(stderr, "curbside-replay: --model is required (see --help)\n"), 2;

  auto bundle = curbside::load_bundle(model);
  if (!bundle) return fail(bundle.status());
  auto builder = curbside::client::FrameBuilder::from_bundle(*bundle);
  if (!builder) return fail(builder.status());
  auto ds = curbside::data::read_psi_tree(data_root, ro);
  if (!ds) return fail(ds.status());
  if (perception_only) curbside::data::drop_annotator_inputs(*ds);
  const auto plan = curbside::client::make_replay_plan(*ds, vehicles);
  if (plan.scene_frames == 0)
    return fail(curbside::invalid_argument(data_root + ": no 15-frame window in the selected splits"));
  std::vector<curbside::data::FeatureExtractor::VideoCache> caches;
  caches.reserve(ds->videos.size());
  for (const auto& v : ds->videos) caches.push_back(builder->extractor().prepare(v));

  std::ofstream csv;
  if (!dump_csv.empty()) {
    csv.open(dump_csv);
    if (!csv) return fail(curbside::not_found(dump_csv + ": cannot open for writing"));
    write_csv_header(csv, builder->schema());
  }

  auto participant = curbside::client::make_client_participant({"curbside-replay", profile, domain, partitions});
  if (!participant) return fail(participant.status());
  const auto wait_match = std::chrono::milliseconds(static_cast<long>(wait_match_s * 1000));
  auto statuses = curbside::client::StatusSubscriber::create(**participant);
  if (!statuses) return fail(statuses.status());
  curbside::client::ReaderMatch reader_match;
  // The services' statuses before our writer exists (TRANSIENT_LOCAL: the latest arrives on match).
  std::vector<curbside::msg::ServiceStatus> seen;
  (*statuses)->poll(seen, std::chrono::milliseconds(1500));
  for (const auto& st : seen) reader_match.before(st);
  auto pub = curbside::client::FeaturePublisher::create(**participant, &builder->schema());
  if (!pub) return fail(pub.status());
  if (!(*pub)->wait_for_matched(1, wait_match)) {
    return fail(
        curbside::unavailable("no service matched curbside/features within " + std::to_string(wait_match_s) + " s"));
  }
  if (!wait_for_reader_match(**statuses, reader_match, curbside::dds::now_ns(), wait_match)) {
    std::fprintf(stderr,
                 "curbside-replay: no status within --wait-match-s says the service's reader matched this writer "
                 "(waiting for: %s); the first frames may be lost\n",
                 reader_match.waiting_for().empty() ? "any status" : reader_match.waiting_for().c_str());
  }

  const bool tty = isatty(STDERR_FILENO) != 0;
  std::vector<size_t> pos(plan.timelines.size(), 0);
  std::vector<uint64_t> seq(plan.timelines.size(), 0);
  long frames = 0, pedestrians = 0, refused = 0;
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  const auto period = std::chrono::duration<double>(1.0 / (30.0 * speed));
  long tick = 0;
  bool done = false;
  while (!done && !g_stop) {
    done = true;
    for (size_t v = 0; v < plan.timelines.size() && !g_stop; ++v) {
      const auto& tl = plan.timelines[v];
      if (tl.empty()) continue;
      if (pos[v] >= tl.size()) {
        if (!loop) continue;
        pos[v] = 0;
      }
      done = false;
      const auto& sf = tl[pos[v]++];
      builder->begin(static_cast<uint32_t>(v), seq[v]++, curbside::dds::now_ns());
      for (int32_t wi : sf.windows) {
        const auto& w = ds->windows[static_cast<size_t>(wi)];
        if (auto s = builder->add(curbside::client::replay_track_id(*ds, w), curbside::data::WindowView(*ds, w),
                                  caches[static_cast<size_t>(sf.video)]);
            !s.ok()) {
          std::fprintf(stderr, "curbside-replay: %s/frame %d: %s (pedestrian left out)\n",
                       ds->videos[static_cast<size_t>(sf.video)].name.c_str(), sf.frame_id, s.message().c_str());
        }
      }
      if (auto s = (*pub)->publish(builder->frame()); !s.ok()) {
        ++refused;
        --seq[v];
        std::fprintf(stderr, "curbside-replay: vehicle %zu: %s\n", v, s.to_string().c_str());
        continue;
      }
      if (csv.is_open()) write_csv_rows(csv, builder->frame());
      ++frames;
      pedestrians += static_cast<long>(builder->frame().pedestrians().size());
      if (max_frames > 0 && frames >= max_frames) {
        done = true;
        break;
      }
    }
    ++tick;
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    if (duration_s > 0 && elapsed >= duration_s) break;
    if (!quiet && now - last_progress > std::chrono::seconds(1)) {
      last_progress = now;
      std::fprintf(stderr, "%sreplay: %ld frames, %ld pedestrians, %zu vehicles, %.1f frames/s per vehicle, %.0f s%s",
                   tty ? "\r" : "", frames, pedestrians, plan.timelines.size(), static_cast<double>(tick) / elapsed,
                   elapsed, tty ? "   " : "\n");
    }
    if (!afap && !done) {
      std::this_thread::sleep_until(t0 +
                                    std::chrono::duration_cast<std::chrono::steady_clock::duration>(period * tick));
    }
  }
  if (!quiet && tty) std::fprintf(stderr, "\n");
  if (!(*pub)->wait_for_acknowledgments(std::chrono::milliseconds(5000))) {
    std::fprintf(stderr, "curbside-replay: not every frame was acknowledged within 5 s\n");
  }
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("replay: %ld frames, %ld pedestrians, %zu vehicles, %.1f s, %ld refused\n", frames, pedestrians,
              plan.timelines.size(), elapsed, refused);
  return refused > 0 ? 1 : 0;
}
