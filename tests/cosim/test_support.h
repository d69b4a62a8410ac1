#pragma once
// Helpers of the cosim tests: running the gnep-cosim program as a user
// would, and the data folder; the shared ones (temporary folders, files)
// from gnep_test_support.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "gnep/test_support/files.h"

namespace gnep::cosim::testing {

using test_support::fresh_temp_dir;
using test_support::read_text;
using test_support::write_text;

#ifdef GNEP_COSIM_BINARY
// The gnep-cosim program of this build (its tests' targets define it).
inline const std::string kCosimBinary = GNEP_COSIM_BINARY;
#endif

struct ProcessResult {
  int exit_status = -1;
  std::string out;
  std::string err;
};

// Runs a shell command line, capturing its output in files under `dir`.
inline ProcessResult run_process(const std::string& command, const std::filesystem::path& dir) {
  const auto out = dir / "stdout.txt", err = dir / "stderr.txt";
  const int status = std::system((command + " >" + out.string() + " 2>" + err.string() + " </dev/null").c_str());
  ProcessResult r;
  r.exit_status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = read_text(out);
  r.err = read_text(err);
  return r;
}

inline std::filesystem::path data_dir() { return GNEP_DATA_DIR; }

}  // namespace gnep::cosim::testing
