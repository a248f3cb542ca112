// End to end on the `tiny` synthetic preset: curbside-synth -> curbside-data extract ->
// curbside-train --preset quick -> the Eigen engine loads the bundle, reproduces the trainer's
// test predictions and scores above floors that a broken recipe would miss.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "curbside/data/feature_dataset.hpp"
#include "curbside/eval/classification.hpp"
#include "curbside/model/bundle.hpp"
#include "curbside/model/model.hpp"
#include "curbside/model/workspace.hpp"

namespace curbside {
namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

// Runs `cmd`, returns its exit code and puts its stderr in *err.
int run_capture(const std::string& cmd, std::string* err) {
  // One file per process: CTest runs these cases in parallel processes.
  const fs::path f = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / ("cli_stderr_" + std::to_string(getpid()) + ".txt");
  fs::create_directories(f.parent_path());
  const int rc = std::system((cmd + " > /dev/null 2> " + f.string()).c_str());
  std::ifstream in(f);
  std::stringstream ss;
  ss << in.rdbuf();
  *err = ss.str();
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(TrainCli, BadArgumentsExitTwoNamingTheArgument) {
  const std::string train = (fs::path(CURBSIDE_BINARY_DIR) / "bin" / "curbside-train").string();
  std::string err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --preset slow", &err), 2);
  EXPECT_NE(err.find("--preset: unknown preset 'slow' (expected paper, shipped or quick)"), std::string::npos) << err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --ablate head", &err), 2);
  EXPECT_NE(err.find("--ablate: unknown stream 'head'"), std::string::npos) << err;
  // The form of a value is the command line's to check; its range is TrainOptions::validate()'s.
  EXPECT_EQ(run_capture(train + " --toy 5 --out x", &err), 2);
  EXPECT_NE(err.find("--toy: expected an integer >= 10, got '5'"), std::string::npos) << err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --dropout abc", &err), 2);
  EXPECT_NE(err.find("--dropout: expected a number, got 'abc'"), std::string::npos) << err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --epochs 2.5", &err), 2);
  EXPECT_NE(err.find("--epochs: expected an integer, got '2.5'"), std::string::npos) << err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --input-noise 1,2", &err), 2);
  EXPECT_NE(err.find("--input-noise: expected one number >= 0 or four separated by commas, got '1,2'"),
            std::string::npos)
      << err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --mixup-alpha -1", &err), 2);
  EXPECT_NE(err.find("--mixup-alpha: expected a number >= 0, got -1"), std::string::npos) << err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --label-smoothing 0.5", &err), 2);
  EXPECT_NE(err.find("--label-smoothing: expected a number in [0, 0.5), got 0.5"), std::string::npos) << err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --seeds 0", &err), 2);
  EXPECT_NE(err.find("--seeds: expected an integer >= 1, got 0"), std::string::npos) << err;
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --select-within-se 1", &err), 2);
  EXPECT_NE(err.find("--select-within-se: needs --select-every > 0"), std::string::npos) << err;
  // Overrides apply to the preset's values: the shipped recipe selects within 1 SE, so turning
  // its selection off alone is refused the same way.
  EXPECT_EQ(run_capture(train + " --toy 100 --out x --preset shipped --select-every 0", &err), 2);
  EXPECT_NE(err.find("--select-within-se: needs --select-every > 0"), std::string::npos) << err;
  EXPECT_EQ(run_capture(train + " --toy 100", &err), 2);
  EXPECT_NE(err.find("--out: missing"), std::string::npos) << err;
}

TEST(TrainCli, OptionsThatWereNotAdoptedAreUnknown) {
  const std::string train = (fs::path(CURBSIDE_BINARY_DIR) / "bin" / "curbside-train").string();
  std::string err;
  for (const char* flag : {"--ema-decay 0.9", "--text-noise 1", "--feature-noise height_px=0", "--feature-dropout 0.1",
                           "--soft-targets --soft-target-weight 0.5"}) {
    EXPECT_EQ(run_capture(train + " --toy 100 --out x " + flag, &err), 2) << flag;
    const std::string name = std::string(flag).substr(std::string(flag).rfind("--"));
    EXPECT_NE(err.find("not expected"), std::string::npos) << flag << ": " << err;
    EXPECT_NE(err.find(name.substr(0, name.find(' '))), std::string::npos) << flag << ": " << err;
  }
}

// The preset's name travels into the bundle's provenance and the report, with the options it
// stands for; options that were removed are not recorded.
TEST(TrainCli, ShippedPresetIsRecordedInTheBundleAndTheReport) {
  const fs::path bin = fs::path(CURBSIDE_BINARY_DIR) / "bin";
  const fs::path tmp = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "train_shipped_preset";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  const fs::path bundle = tmp / "bundle";
  ASSERT_EQ(run((bin / "curbside-train").string() + " --toy 200 --out " + bundle.string() +
                " --preset shipped --epochs 2 --samples-per-epoch 256 --seeds 1 --threads 1 --no-progress"),
            0);
  auto b = load_bundle(bundle.string());
  ASSERT_TRUE(b.ok()) << b.status().to_string();
  EXPECT_EQ(b->provenance["preset"], "shipped");
  nlohmann::json o = b->provenance["options"];
  EXPECT_EQ(o["preset"], "shipped");
  EXPECT_EQ(o["epochs"], 2);                                                 // the override
  EXPECT_EQ(o["samples_per_epoch"], 256);                                    // the override
  EXPECT_EQ(o["n_seeds"], 1);                                                // the override
  EXPECT_EQ(o["input_noise"], nlohmann::json::array({2.0, 2.0, 2.0, 2.0}));  // the preset's
  EXPECT_EQ(o["select_every"], 5);
  EXPECT_EQ(o["select_within_se"], 1.0);
  EXPECT_EQ(o["fit_bias"], true);
  EXPECT_EQ(o["soft_targets"], true);
  EXPECT_EQ(o["d"], 128);
  for (const char* gone : {"ema_decay", "text_noise", "feature_noise", "feature_dropout", "soft_target_weight"}) {
    EXPECT_FALSE(o.contains(gone)) << gone;
  }
  std::ifstream metrics(bundle / "report" / "metrics.json");
  nlohmann::json m = nlohmann::json::parse(metrics);
  EXPECT_EQ(m["run"]["preset"], "shipped") << m.dump().substr(0, 400);
  std::ifstream md(bundle / "report" / "report.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("Preset `shipped`"), std::string::npos);
}

TEST(TrainCli, MissingDatasetExitsOneNamingTheDirectory) {
  const fs::path dir = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "no_such_features";
  fs::remove_all(dir);
  std::string err;
  const std::string train = (fs::path(CURBSIDE_BINARY_DIR) / "bin" / "curbside-train").string();
  EXPECT_EQ(run_capture(train + " --data " + dir.string() + " --out " + dir.string() + "_out", &err), 1);
  EXPECT_NE(err.find("no_such_features"), std::string::npos) << err;
}

TEST(TrainTiny, QuickPresetOnTinySyntheticDataLoadsInTheEngineAndBeatsTheFloors) {
  const fs::path bin = fs::path(CURBSIDE_BINARY_DIR) / "bin";
  const fs::path tmp = fs::path(CURBSIDE_BINARY_DIR) / "test_tmp" / "train_tiny";
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  // 64 videos, not tiny's 16: few validation tracks give an unstable threshold. After the
  // label-side refit the validation threshold of 16 videos predicted every test window
  // positive (MCC 0), and so did 48 videos' once the box jitter revealed the clarity (its
  // validation threshold was 0.05, at validation F1 0.957), as synth_end_to_end_tests found for AUC.
  ASSERT_EQ(run((bin / "curbside-synth").string() + " --out " + (tmp / "tree").string() +
                " --preset tiny --videos 64 --seed 1"),
            0);
  ASSERT_EQ(run((bin / "curbside-data").string() + " extract " + (tmp / "tree").string() + " --out " +
                (tmp / "features").string()),
            0);
  ASSERT_EQ(run((bin / "curbside-train").string() + " --data " + (tmp / "features").string() + " --out " +
                (tmp / "bundle").string() + " --preset quick --seeds 1 --threads 1 --no-progress"),
            0);

  auto model = Model::load((tmp / "bundle").string());
  ASSERT_TRUE(model.ok()) << model.status().to_string();
  auto ds = data::load_feature_dataset((tmp / "features").string());
  ASSERT_TRUE(ds.ok()) << ds.status().to_string();
  const data::FeatureSplit& test = ds->split("test");
  ASSERT_GT(test.n, 100);
  const int na = ds->schema.dim(Stream::attention), np = ds->schema.dim(Stream::positional);
  const int ns = ds->schema.dim(Stream::situational);
  const int n = static_cast<int>(test.n);
  std::vector<RawSample> samples(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    samples[static_cast<size_t>(i)] = {test.attention.data() + i * na,   na, test.positional.data() + i * np, np,
                                       test.situational.data() + i * ns, ns};
  }
  auto ws = Workspace::create(**model, n);
  ASSERT_TRUE(ws.ok());
  std::vector<PedestrianOutput> out(static_cast<size_t>(n));
  ASSERT_EQ((*model)->infer(samples.data(), n, *ws, out.data()), ErrorCode::ok);

  // The engine reproduces the trainer's per-sample test predictions (column p_cal of the CSV).
  std::ifstream csv(tmp / "bundle" / "report" / "predictions_test.csv");
  std::string line;
  std::getline(csv, line);
  ASSERT_EQ(line.rfind("video,track,frame,label,soft_label,p_raw,p_cal,", 0), 0u) << line;
  std::vector<double> p_cal;
  std::vector<int> y, shifted;
  std::vector<double> d2;
  for (int i = 0; i < n; ++i) {
    ASSERT_TRUE(std::getline(csv, line)) << "row " << i;
    std::stringstream ss(line);
    std::string cell;
    std::vector<std::string> cells;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    ASSERT_GE(cells.size(), 13u);
    EXPECT_NEAR(std::stod(cells[6]), out[static_cast<size_t>(i)].p_cal, 1e-5) << "row " << i;
    p_cal.push_back(out[static_cast<size_t>(i)].p_cal);
    d2.push_back(out[static_cast<size_t>(i)].d2);
    y.push_back(test.label[static_cast<size_t>(i)] != 0.0f);
    shifted.push_back(test.shifted[static_cast<size_t>(i)]);
  }
  // Floors (observed with these 64 videos: AUC 0.82 on the normal scenes, MCC 0.28,
  // shifted-scene AUROC 0.985). A recipe that does not learn scores AUC ~0.5 and MCC ~0;
  // inverted labels score below 0.5. AUC is scored on the normal scenes: the model reads the
  // shifted family's erratic motion as dithering, so its AUC over all windows (0.75) says more
  // about the shift than about the recipe.
  std::vector<double> p_normal;
  std::vector<int> y_normal;
  for (size_t i = 0; i < p_cal.size(); ++i) {
    if (shifted[i]) continue;
    p_normal.push_back(p_cal[i]);
    y_normal.push_back(y[i]);
  }
  EXPECT_GT(eval::auc_roc(p_normal, y_normal), 0.70);
  const auto c = eval::confusion_at(p_cal, y, (*model)->config().calibration.threshold);
  EXPECT_GT(eval::mcc(c), 0.08);
  EXPECT_GT(eval::auc_roc(d2, shifted), 0.80);
}

}  // namespace
}  // namespace curbside
