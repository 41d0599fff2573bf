// `clogsim arch-finder`: the arches of a run's clogged states found again from arches.jsonl. With
// the run's own contact tolerance every arch must come back as the run removed it (the reader,
// the radii, the silo and the wall skin are those of the run); with tolerance 0 the event-driven
// engine's disks, which rest at positive gaps, touch nothing, so no arch is found.
#include <gtest/gtest.h>

#include <filesystem>
#include <sstream>

#include "core/settings.hpp"
#include "tests/support/files.hpp"
#include "tools/commands.hpp"

namespace clogsim {
namespace {

namespace fs = std::filesystem;

// 30 disks (a quarter small), clogs ended after 0.3 s: several arch removals in 3 s.
fs::path small_run() {
  const fs::path out = fs::temp_directory_path() / "clogsim_arch_finder_run";
  fs::remove_all(out);
  EXPECT_EQ(run_command({"--set", "experiment.n_disks=30", "--set", "experiment.mixing_ratio=0.25",
                         "--set", "experiment.settle_time=0.2", "--set", "experiment.clog_time=0.3",
                         "--duration", "3", "--seed", "12", "--out", out.string(), "--quiet"}),
            0);
  return out;
}

std::string finder(const std::vector<std::string>& args) {
  testing::internal::CaptureStdout();
  EXPECT_EQ(arch_finder_command(args), 0);
  return testing::internal::GetCapturedStdout();
}

TEST(ArchFinder, TheRunsOwnToleranceFindsEveryArchAgainAndZeroFindsNone) {
  const fs::path run = small_run();
  const fs::path csv = fs::temp_directory_path() / "clogsim_arch_finder.csv";
  const std::string text =
      finder({run.string(), "--tolerance", "0.05", "--tolerance", "0", "--out", csv.string()});
  std::istringstream rows(test_support::slurp(csv));
  std::string line;
  std::getline(rows, line);
  EXPECT_EQ(line, "run,record,time,tolerance,recorded,found,same");
  int same_at_default = 0, same_at_zero = 0, records = 0;
  while (std::getline(rows, line)) {
    std::vector<std::string> field;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) field.push_back(cell);
    ASSERT_EQ(field.size(), 7u) << line;
    const bool at_zero = std::stod(field[3]) == 0.0;
    (at_zero ? same_at_zero : same_at_default) += field[6] == "1";
    records += !at_zero;
  }
  ASSERT_GT(records, 0) << "no clog was ended: the test exercises nothing\n" << text;
  EXPECT_EQ(same_at_default, records) << text;
  EXPECT_EQ(same_at_zero, 0) << text;
  EXPECT_NE(text.find("the run would be the same"), std::string::npos) << text;
  EXPECT_NE(text.find("the run would diverge at record 0"), std::string::npos) << text;
}

TEST(ArchFinder, BadInputIsRefused) {
  auto refusal = [](const std::vector<std::string>& args) -> std::string {
    try {
      arch_finder_command(args);
    } catch (const SettingsError& e) {
      return e.what();
    }
    return "ACCEPTED";
  };
  EXPECT_NE(refusal({"--tolerance", "0.05"}).find("needs run folders"), std::string::npos);
  EXPECT_NE(refusal({"/nonexistent", "--tolerance", "0.05"}).find("is not a run folder"),
            std::string::npos);
  const std::string dir = fs::temp_directory_path().string();
  EXPECT_NE(refusal({dir}).find("needs at least one --tolerance"), std::string::npos);
  EXPECT_NE(refusal({dir, "--tolerance", "2"}).find("outside [0, 1]"), std::string::npos);
}

}  // namespace
}  // namespace clogsim
