#include "gnep/cosim/output/atomic_file.h"

#include <gtest/gtest.h>

#include "test_support.h"

namespace gnep::cosim {
namespace {

using testing::fresh_temp_dir;
using testing::read_text;

TEST(AtomicFile, WritesAndReplacesWholeFiles) {
  const auto dir = fresh_temp_dir("atomic");
  write_file_atomically(dir / "a.json", "first\n");
  EXPECT_EQ(read_text(dir / "a.json"), "first\n");
  write_file_atomically(dir / "a.json", "second\n");
  EXPECT_EQ(read_text(dir / "a.json"), "second\n");
  // No temporary is left beside the target.
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) files += entry.is_regular_file();
  EXPECT_EQ(files, 1);
}

TEST(AtomicFile, UnwritableFolderIsAnErrorNamingTheFile) {
  try {
    write_file_atomically("/nonexistent_dir_for_gnep/summary.json", "x");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("summary.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gnep::cosim
