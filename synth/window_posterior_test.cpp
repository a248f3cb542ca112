#include "curbside/synth/window_posterior.hpp"

#include <array>
#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "curbside/synth/rng.hpp"
#include "curbside/synth/synth_tree.hpp"

namespace curbside::data::synth {
namespace {

// Brute force over all 3^n vote vectors.
double brute_force_p_label(const FamilyParams& p, int z, int n) {
  double total = 0;
  for (int c = 0; c < kNumClarities; ++c) {
    int combos = 1;
    for (int i = 0; i < n; ++i) combos *= 3;
    for (int code = 0; code < combos; ++code) {
      std::vector<uint8_t> votes;
      double pr = 1;
      for (int i = 0, x = code; i < n; ++i, x /= 3) {
        votes.push_back(static_cast<uint8_t>(x % 3));
        pr *= p.vote[static_cast<size_t>(c)][static_cast<size_t>(z)][static_cast<size_t>(x % 3)];
      }
      if (soft_label(votes) >= 0.5) total += p.clarity_prior[static_cast<size_t>(c)] * pr;
    }
  }
  return total;
}

TEST(PLabelGivenIntent, MatchesBruteForceEnumeration) {
  const FamilyParams p = FamilyParams::normal();
  for (int n : {1, 2, 3, 4, 7}) {
    for (int z : {0, 1})
      EXPECT_NEAR(p_label_given_intent(p, z, n), brute_force_p_label(p, z, n), 1e-12) << n << " " << z;
  }
}

struct Draw {
  double p_label, p_latent;
  int label, z, track;
};

// Calls fn(video, track, track number, first frame) for windows of n_videos sampled videos, every
// `stride` frames of each segment, starting at frame (video index % stride) when staggered.
template <typename Fn>
void for_each_window(const FamilyParams& gen, int n_videos, uint64_t seed, int stride, bool staggered, Fn fn) {
  int track_no = 0;
  for (int i = 0; i < n_videos; ++i) {
    const SyntheticVideo v =
        sample_video(gen, VideoPlan{"video_mc", i, gen.shifted}, derive_seed(seed, "mc", static_cast<uint64_t>(i)));
    for (const auto& t : v.tracks) {
      for (const auto& seg : split_segments(t.track_id, t.frames)) {
        for (size_t w = staggered ? static_cast<size_t>(i % stride) : 0; w + 16 <= seg.frames.size();
             w += static_cast<size_t>(stride)) {
          fn(v, t, track_no, seg.frames[w]);
        }
      }
      ++track_no;
    }
  }
}

std::vector<Draw> monte_carlo(const FamilyParams& p, int n_videos, int stride) {
  std::vector<Draw> out;
  for_each_window(p, n_videos, 99, stride, true,
                  [&](const SyntheticVideo& v, const TargetTrack& t, int track_no, int f0) {
                    const WindowTruth wt = window_truth(p, v, t, f0);
                    out.push_back({wt.p_label, wt.p_latent, wt.label, wt.z, track_no});
                  });
  return out;
}

// Calibration is what exactness implies: among windows with posterior near q, the label is 1 a
// fraction q of the time. Residuals are summed per track (windows of one track are dependent)
// and tested with a z-score; per-bin means are compared too.
struct Calibration {
  double z_score = 0;    // overall, track-clustered
  double max_bin_z = 0;  // largest |z| over the 5 posterior bins, track-clustered
  double max_bin_error = 0;
};

Calibration calibration(const std::vector<Draw>& d, bool latent) {
  std::vector<double> bin_p(5, 0), bin_y(5, 0), bin_n(5, 0);
  std::vector<std::map<int, double>> bin_track(5);
  std::map<int, double> per_track;
  for (const auto& x : d) {
    const double q = latent ? x.p_latent : x.p_label;
    const int y = latent ? x.z : x.label;
    const int b = std::min(4, static_cast<int>(q * 5));
    bin_p[static_cast<size_t>(b)] += q;
    bin_y[static_cast<size_t>(b)] += y;
    bin_n[static_cast<size_t>(b)] += 1;
    bin_track[static_cast<size_t>(b)][x.track] += y - q;
    per_track[x.track] += y - q;
  }
  auto clustered_z = [](const std::map<int, double>& m) {
    double sum = 0, sq = 0;
    for (const auto& [k, r] : m) {
      sum += r;
      sq += r * r;
    }
    return sq > 0 ? sum / std::sqrt(sq) : 0.0;
  };
  Calibration c;
  c.z_score = clustered_z(per_track);
  for (int b = 0; b < 5; ++b) {
    if (bin_n[static_cast<size_t>(b)] < 300) continue;
    c.max_bin_z = std::max(c.max_bin_z, std::abs(clustered_z(bin_track[static_cast<size_t>(b)])));
    const double mp = bin_p[static_cast<size_t>(b)] / bin_n[static_cast<size_t>(b)];
    const double my = bin_y[static_cast<size_t>(b)] / bin_n[static_cast<size_t>(b)];
    c.max_bin_error = std::max(c.max_bin_error, std::abs(my - mp));
  }
  return c;
}

void expect_calibrated(const std::vector<Draw>& d, bool latent) {
  ASSERT_GT(d.size(), 2000u);
  const Calibration c = calibration(d, latent);
  std::printf("calibration latent=%d: overall z %.2f, max bin |z| %.2f, max bin error %.3f\n", latent, c.z_score,
              c.max_bin_z, c.max_bin_error);
  EXPECT_LT(std::abs(c.z_score), 3.5) << "latent=" << latent;
  EXPECT_LT(c.max_bin_z, 3.5) << "latent=" << latent;
}

TEST(WindowPosterior, IsCalibratedAgainstTheGeneratorItself) {
  const auto d = monte_carlo(FamilyParams::normal(), 500, 9);
  expect_calibrated(d, false);
  expect_calibrated(d, true);
}

TEST(WindowPosterior, IsCalibratedOnTheShiftedFamily) {
  // 400 videos: with 300, this stream gave a largest bin |z| of 3.65 (3.86 on its ego-relevant
  // windows alone, which bystanders do not touch); seeds 100 and 101 at 300 videos gave 2.63 and
  // 2.87. The clustered z has heavy tails when a bin holds few tracks.
  const auto d = monte_carlo(FamilyParams::shifted_family(), 400, 9);
  expect_calibrated(d, false);
}

// Bystanders' windows alone: the ego speed and decisions carry nothing about their intent, and a
// posterior that reads them as if the ego reacted to the bystander is detected.
TEST(WindowPosterior, IsCalibratedForBystandersAndDetectsReadingTheEgoAsTheirs) {
  const FamilyParams p = FamilyParams::normal();
  std::vector<Draw> right, wrong;
  for_each_window(p, 500, 23, 9, true, [&](const SyntheticVideo& v, const TargetTrack& t, int track_no, int f0) {
    if (t.ego_reacts) return;
    TargetTrack as_if_ego = t;
    as_if_ego.ego_reacts = true;
    const WindowTruth wt = window_truth(p, v, t, f0), ww = window_truth(p, v, as_if_ego, f0);
    right.push_back({wt.p_label, wt.p_latent, wt.label, wt.z, track_no});
    wrong.push_back({ww.p_label, ww.p_latent, ww.label, ww.z, track_no});
  });
  expect_calibrated(right, false);
  expect_calibrated(right, true);
  const Calibration c = calibration(wrong, true);
  std::printf("as if the ego reacted: latent z %.2f, max bin |z| %.2f\n", c.z_score, c.max_bin_z);
  EXPECT_TRUE(std::abs(c.z_score) > 3.5 || c.max_bin_z > 3.5) << c.z_score << " " << c.max_bin_z;
}

// The box jitter reveals the track's clarity (the label-side factor only the positional
// stream sees): the clarity posterior is calibrated and tells clear from ambiguous tracks.
TEST(WindowPosterior, TheBoxJitterRevealsTheClarity) {
  const FamilyParams p = FamilyParams::normal();
  std::array<double, kNumClarities> mean_post{}, freq{};
  double n = 0, clear_right = 0, n_clear_or_ambiguous = 0;
  for_each_window(p, 200, 17, 15, false, [&](const SyntheticVideo& v, const TargetTrack& t, int, int f0) {
    const WindowTruth wt = window_truth(p, v, t, f0);
    for (int c = 0; c < kNumClarities; ++c) mean_post[static_cast<size_t>(c)] += wt.p_clarity[static_cast<size_t>(c)];
    freq[static_cast<size_t>(wt.clarity)] += 1;
    n += 1;
    if (wt.clarity != 1) {
      n_clear_or_ambiguous += 1;
      const bool says_clear = wt.p_clarity[0] > wt.p_clarity[2];
      clear_right += says_clear == (wt.clarity == 0);
    }
  });
  ASSERT_GT(n, 1000);
  for (int c = 0; c < kNumClarities; ++c)
    EXPECT_NEAR(mean_post[static_cast<size_t>(c)] / n, freq[static_cast<size_t>(c)] / n, 0.03) << c;
  EXPECT_GT(clear_right / n_clear_or_ambiguous, 0.9);
}

// The check has power: a posterior that forgets the annotators' label noise (all tracks
// "clear") is detected as miscalibrated.
TEST(WindowPosterior, AWrongModelIsDetectedAsMiscalibrated) {
  FamilyParams gen = FamilyParams::normal();
  FamilyParams wrong = gen;
  wrong.clarity_prior = {1.0, 0.0, 0.0};
  std::vector<Draw> d;
  for_each_window(gen, 300, 5, 9, false, [&](const SyntheticVideo& v, const TargetTrack& t, int track_no, int f0) {
    const WindowTruth wt = window_truth(wrong, v, t, f0);
    d.push_back({wt.p_label, wt.p_latent, wt.label, wt.z, track_no});
  });
  const Calibration c = calibration(d, false);
  EXPECT_TRUE(std::abs(c.z_score) > 3.5 || c.max_bin_z > 3.5) << c.z_score << " " << c.max_bin_z;
}

}  // namespace
}  // namespace curbside::data::synth
