#include "gnep/cosim/sweep/sweep_plan.h"

#include <gtest/gtest.h>

#include <set>

#include "gnep/core/input_error.h"

namespace gnep::cosim {
namespace {

TEST(SweepPlan, PaperSetIsTableIInOrder) {
  const auto scenarios = sweep_scenarios("paper");
  ASSERT_EQ(scenarios.size(), 4u);
  EXPECT_EQ(scenarios[0].first, "paper_1");
  EXPECT_EQ(scenarios[1].second, (std::vector<double>{11, 14, 17, 8}));
  EXPECT_EQ(scenarios[3].second, (std::vector<double>{17, 14, 8, 11}));
}

TEST(SweepPlan, AllSetIsEveryPermutationOnce) {
  const auto scenarios = sweep_scenarios("all");
  ASSERT_EQ(scenarios.size(), 24u);
  std::set<std::vector<double>> distinct;
  std::set<std::string> names;
  for (const auto& [name, prefs] : scenarios) {
    distinct.insert(prefs);
    names.insert(name);
  }
  EXPECT_EQ(distinct.size(), 24u);
  EXPECT_EQ(names.size(), 24u);
  // The Table I permutations keep their paper names.
  EXPECT_EQ(names.count("paper_4"), 1u);
  EXPECT_EQ(names.count("perm_8_11_14_17"), 1u);
  EXPECT_THROW(sweep_scenarios("some"), core::InputError);
}

TEST(SweepPlan, TrialsDifferBySeedAndEveryRunHasItsOwnFolder) {
  SweepOptions options;
  options.out_dir = "/tmp/sweep";
  options.trials = 3;
  options.base_seed = 10;
  options.planners = {"gnep", "sumo"};
  const auto jobs = make_sweep_plan(options);
  ASSERT_EQ(jobs.size(), 4u * 3u * 2u);
  std::set<std::string> dirs;
  for (const auto& job : jobs) {
    dirs.insert(job.run_dir.string());
    EXPECT_EQ(job.seed, 10u + static_cast<unsigned>(job.trial));
  }
  EXPECT_EQ(dirs.size(), jobs.size());
  EXPECT_EQ(jobs.front().run_dir, std::filesystem::path("/tmp/sweep/runs/paper_1/gnep/trial0"));
}

}  // namespace
}  // namespace gnep::cosim
