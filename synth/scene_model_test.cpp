#include "curbside/synth/scene_model.hpp"

#include <cctype>

#include <gtest/gtest.h>

#include "curbside/synth/description_text.hpp"

namespace curbside::data::synth {
namespace {

std::string lower(std::string s) {
  for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

SyntheticVideo sample(uint64_t seed, bool shifted = false) {
  const FamilyParams p = shifted ? FamilyParams::shifted_family() : FamilyParams::normal();
  return sample_video(p, VideoPlan{"video_0001", 0, shifted}, seed);
}

TEST(SoftLabel, CountsNotSureAsHalfAVote) {
  EXPECT_DOUBLE_EQ(soft_label({kCross, kNotSure, kNotCross, kNotCross}), (1 + 0.5) / 4);
  EXPECT_DOUBLE_EQ(soft_label({kNotSure, kNotSure}), 0.5);
}

TEST(StationaryIntent, IsTheLogisticOfTheSceneCounts) {
  const FamilyParams p = FamilyParams::normal();
  EXPECT_NEAR(p.stationary_intent(2, 2), 1 / (1 + std::exp(-p.prior_b0)), 1e-12);
  EXPECT_NEAR(p.stationary_intent(4, 2), 1 / (1 + std::exp(-(p.prior_b0 + 2 * p.prior_b_vehicles))), 1e-12);
}

// The sampler normalises a categorical law but p_label_given_intent uses the vote rows as they
// are, so a row that does not sum to one would make the sidecar posterior inexact.
TEST(FamilyParams, LabelSideLawsAreProbabilityDistributions) {
  for (const FamilyParams& p : {FamilyParams::normal(), FamilyParams::shifted_family()}) {
    for (const auto& by_z : p.vote) {
      for (const auto& row : by_z) {
        for (double q : row) EXPECT_GE(q, 0.0);
        EXPECT_NEAR(row[0] + row[1] + row[2], 1.0, 1e-12);
      }
    }
    EXPECT_NEAR(p.clarity_prior[0] + p.clarity_prior[1] + p.clarity_prior[2], 1.0, 1e-12);
    // The role is observable only if the largest bystander box, grown over a whole video, stays
    // below the smallest ego-relevant one.
    EXPECT_LT(p.far_h0_max * (1.0 + (kMaxVideoFrames - 1) * p.max_growth_per_frame), p.near_h0_min);
    EXPECT_NEAR(p.first_annotated_prior[0] + p.first_annotated_prior[1] + p.first_annotated_prior[2], 1.0, 1e-12);
  }
}

TEST(SampleVideo, TracksAreOnTheKeyGridAndEgoRelevantOnesDoNotOverlap) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    const SyntheticVideo v = sample(seed);
    ASSERT_FALSE(v.tracks.empty());
    int prev_end = -1;
    for (const auto& t : v.tracks) {
      EXPECT_EQ(t.start_frame % kPhaseFrames, 0);
      if (t.ego_reacts) {
        EXPECT_GT(t.start_frame, prev_end);
        prev_end = t.end_frame();
      }
      EXPECT_LE(t.end_frame(), kMaxVideoFrames - 1);
      EXPECT_LT(t.end_frame(), v.n_frames);
      EXPECT_EQ(t.z.size(), static_cast<size_t>(t.n_phases + 1));
      // Every key moment is observed (gaps never cover one), first and last frame included.
      for (int j = 0; j <= t.n_phases; ++j) {
        EXPECT_TRUE(std::binary_search(t.frames.begin(), t.frames.end(), t.start_frame + j * kPhaseFrames));
      }
      // The pedestrian stays on its side of the midline, so its crossing direction is observable.
      for (const auto& b : t.boxes) EXPECT_GT(t.side * (0.5 * (b[0] + b[2]) - kMidline), 0.0);
    }
  }
}

// A bystander lies inside the span of the ego-relevant track before it, its box is smaller than
// any ego-relevant box (so the role is observable), and it stands in for an other-pedestrian
// slot: every frame without a box gap shows n_other_pedestrians + 1 pedestrians in all.
TEST(SampleVideo, BystandersAreObservablyFarAndKeepThePedestrianCount) {
  int bystanders = 0;
  for (uint64_t seed = 1; seed <= 40; ++seed) {
    for (bool shifted : {false, true}) {
      const SyntheticVideo v = sample(seed, shifted);
      const FamilyParams p = shifted ? FamilyParams::shifted_family() : FamilyParams::normal();
      const TargetTrack* owner = nullptr;
      for (const auto& t : v.tracks) {
        for (const auto& b : t.boxes) {
          const double h = b[3] - b[1];
          if (t.ego_reacts) {
            EXPECT_GE(h, p.near_h0_min);
          } else {
            EXPECT_LT(h, p.near_h0_min);
          }
        }
        if (t.ego_reacts) {
          owner = &t;
          continue;
        }
        ++bystanders;
        ASSERT_NE(owner, nullptr);
        EXPECT_GE(t.start_frame, owner->start_frame);
        EXPECT_LE(t.end_frame(), owner->end_frame());
        EXPECT_GE(t.slot, 0);
        EXPECT_LT(t.slot, v.n_other_pedestrians);
      }
      std::vector<int> pedestrians(static_cast<size_t>(v.n_frames), 0), gap(static_cast<size_t>(v.n_frames), 0);
      for (const auto& o : v.others) {
        if (o.type != "pedestrian") continue;
        for (size_t k = 0; k < o.boxes.size(); ++k) ++pedestrians[static_cast<size_t>(o.first_frame) + k];
      }
      std::vector<int> ego_target(static_cast<size_t>(v.n_frames), 0);
      for (const auto& t : v.tracks) {
        for (int f : t.frames) ++pedestrians[static_cast<size_t>(f)];
        for (int f = t.start_frame; f <= t.end_frame() && t.ego_reacts; ++f) ego_target[static_cast<size_t>(f)] = 1;
        for (int f = t.start_frame; f <= t.end_frame(); ++f)
          gap[static_cast<size_t>(f)] |= !std::binary_search(t.frames.begin(), t.frames.end(), f);
      }
      for (int f = 0; f < v.n_frames; ++f) {
        if (gap[static_cast<size_t>(f)] || !ego_target[static_cast<size_t>(f)]) continue;
        EXPECT_EQ(pedestrians[static_cast<size_t>(f)], v.n_other_pedestrians + 1) << "seed " << seed << " frame " << f;
      }
    }
  }
  EXPECT_GT(bystanders, 20);
}

TEST(SampleVideo, VotesOnlyChangeWhenTheIntentSwitches) {
  for (uint64_t seed = 1; seed <= 20; ++seed) {
    for (const auto& t : sample(seed).tracks) {
      for (size_t j = 1; j < t.z.size(); ++j) {
        if (t.z[j] == t.z[j - 1]) {
          EXPECT_EQ(t.votes[j], t.votes[j - 1]);
        }
      }
    }
  }
}

TEST(SampleVideo, SameSeedSameVideo) {
  const SyntheticVideo a = sample(5), b = sample(5), c = sample(6);
  ASSERT_EQ(a.tracks.size(), b.tracks.size());
  EXPECT_EQ(a.tracks[0].boxes, b.tracks[0].boxes);
  EXPECT_EQ(a.tracks[0].desc[0][0].text, b.tracks[0].desc[0][0].text);
  EXPECT_NE(a.speed_kmh, c.speed_kmh);
}

// The text must determine the cue values (that is what makes the posterior exact): every stated
// cue's phrase appears and no phrase of an unstated cue value does.
TEST(Descriptions, CueValuesCanBeReadBackFromTheText) {
  for (bool unseen : {false, true}) {
    const SyntheticVideo v = sample(11, unseen);
    int checked = 0;
    for (const auto& t : v.tracks) {
      for (const auto& phase : t.desc) {
        for (const auto& d : phase) {
          for (int c = 0; c < kNumCues; ++c) {
            for (int value = 1; value <= 2; ++value) {
              bool found = false;
              for (std::string ph : cue_phrases(static_cast<Cue>(c), value, unseen)) {
                if (!ph.empty() && ph[0] == '#') ph = ph.substr(1);
                if (!ph.empty() && ph.back() == '.') ph.pop_back();
                if (lower(d.text).find(lower(ph)) != std::string::npos) found = true;
              }
              if (static_cast<Cue>(c) == Cue::position && value == 1 &&
                  d.text.find(" from the road") != std::string::npos)
                found = true;
              EXPECT_EQ(found, d.cues[static_cast<size_t>(c)] == value)
                  << "cue " << c << " value " << value << ": " << d.text;
            }
          }
          ++checked;
        }
      }
    }
    EXPECT_GT(checked, 50);
  }
}

TEST(Descriptions, NegatedGazeIsWorded) {
  Rng rng(3);
  CueValues cues{};
  cues[static_cast<size_t>(Cue::gaze)] = 2;
  const std::string s = render_description(cues, false, rng);
  bool negated = s.find("hasn't noticed") != std::string::npos || s.find("doesn't see") != std::string::npos ||
                 s.find("is not looking") != std::string::npos || s.find("has not seen") != std::string::npos;
  EXPECT_TRUE(negated) << s;
}

}  // namespace
}  // namespace curbside::data::synth
