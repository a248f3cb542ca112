#include "curbside/planning/cli/curbside_policy_decisions.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

namespace curbside::planning {
namespace {

const char* kHeader =
    "row,id,status,error,logit,p_raw,p_cal,crossing,confidence,kl,kl_score,d2,d2_cc,kl_percentile,d2_percentile,"
    "d2_cc_percentile,abstain,reason\n";

struct CsvFile {
  std::string path;
  explicit CsvFile(const std::string& body) {
    path = (std::filesystem::temp_directory_path() / ("policy_decisions_test_" + std::to_string(::getpid()) + ".csv"))
               .string();
    std::ofstream(path) << body;
  }
  ~CsvFile() { std::remove(path.c_str()); }
};

data::FeatureSplit split_of(const std::vector<data::SampleKey>& keys) {
  data::FeatureSplit sp;
  sp.name = "test";
  sp.n = static_cast<int64_t>(keys.size());
  sp.keys = keys;
  return sp;
}

TEST(CurbsidePolicyDecisions, AppliesThePlannersPolicyToEachAnswer) {
  // Rows: CROSS (p 0.6), NO_CROSS at 0.3 (CAUTION uncertain), clear, abstained (OOD), ambiguous,
  // a rejected row, and a row of another split that must be ignored.
  const CsvFile f(std::string(kHeader) +
                  "1,test/v/track_1/16,ok,,0,0,0.6,1,0.6,0,0.5,1,1,0.5,0.5,0.5,0,none\n"
                  "2,test/v/track_1/17,ok,,0,0,0.3,0,0.7,0,0.5,1,1,0.5,0.5,0.5,0,none\n"
                  "3,test/v/track_1/18,ok,,0,0,0.1,0,0.9,0,0.5,1,1,0.5,0.5,0.5,0,none\n"
                  "4,test/v/track_1/19,ok,,0,0,0.1,0,0.9,0,0.5,1,90,0.5,0.5,0.99,1,out_of_distribution\n"
                  "5,test/v/track_1/20,ok,,0,0,0.45,0,0.55,0,0.5,1,1,0.5,0.5,0.5,1,ambiguous\n"
                  "6,test/v/track_1/21,invalid_argument,row 6: x is NaN,,,,,,,,,,,,,,\n"
                  "7,val/v/track_1/16,ok,,0,0,0.9,1,0.9,0,0.5,1,1,0.5,0.5,0.5,0,none\n");
  const auto sp = split_of({{"v", "track_1", 16},
                            {"v", "track_1", 17},
                            {"v", "track_1", 18},
                            {"v", "track_1", 19},
                            {"v", "track_1", 20},
                            {"v", "track_1", 21}});
  auto a = read_infer_answers(f.path, sp);
  ASSERT_TRUE(a) << a.status().to_string();
  ASSERT_EQ(a->size(), 6u);
  const client::PolicyThresholds th;
  const auto d = policy_decisions(*a, th, std::nullopt);
  const std::vector<std::pair<PlanAction, client::Rule>> expected = {
      {PlanAction::yield, client::Rule::crossing},  {PlanAction::caution, client::Rule::uncertain},
      {PlanAction::go, client::Rule::clear},        {PlanAction::yield, client::Rule::abstained},
      {PlanAction::yield, client::Rule::ambiguous}, {PlanAction::yield, client::Rule::frame_status}};
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(d[i].action, expected[i].first) << i;
    EXPECT_EQ(d[i].rule, static_cast<int>(expected[i].second)) << i;
  }
  // At a threshold of 0.25 on p_cal the second row becomes CROSS; abstentions stay as served.
  const auto t = policy_decisions(*a, th, 0.25);
  EXPECT_EQ(t[1].rule, static_cast<int>(client::Rule::crossing));
  EXPECT_EQ(t[2].rule, static_cast<int>(client::Rule::clear));
  EXPECT_EQ(t[3].rule, static_cast<int>(client::Rule::abstained));
  EXPECT_EQ(policy_rule_names()[static_cast<size_t>(client::Rule::stale)], "stale");
}

TEST(CurbsidePolicyDecisions, NamesAMissingWindowAndABadCell) {
  const CsvFile f(std::string(kHeader) + "1,test/v/track_1/16,ok,,0,0,zero,1,0.6,0,0.5,1,1,0.5,0.5,0.5,0,none\n");
  auto bad = read_infer_answers(f.path, split_of({{"v", "track_1", 16}}));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.status().code(), ErrorCode::invalid_argument);
  EXPECT_NE(bad.status().message().find("line 2: p_cal: 'zero' is not a number"), std::string::npos)
      << bad.status().message();
  const CsvFile g(std::string(kHeader) + "1,test/v/track_1/16,ok,,0,0,0.6,1,0.6,0,0.5,1,1,0.5,0.5,0.5,0,none\n");
  auto missing = read_infer_answers(g.path, split_of({{"v", "track_2", 16}}));
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.status().code(), ErrorCode::not_found);
  EXPECT_NE(missing.status().message().find("no row with id test/v/track_2/16"), std::string::npos);
  const CsvFile h("row,id,status\n");
  auto header = read_infer_answers(h.path, split_of({}));
  ASSERT_FALSE(header);
  EXPECT_NE(header.status().message().find("header: no column 'p_cal'"), std::string::npos)
      << header.status().message();
}

}  // namespace
}  // namespace curbside::planning
