#pragma once
// The collect step of a sweep, the same for every engine: from the run
// directories alone it writes DIR/table.md and DIR/table.csv and draws the
// figures of the first sub-scenario into DIR/figures/. The local engine calls
// it when its runs are done; on Slurm it is the collect job
// (`gnep-cosim sweep-collect DIR`), which runs after every array task.
#include <filesystem>

namespace gnep::cosim {

struct CollectOptions {
  bool figures = true;  // tools/plot_figures.py under Debian's /usr/bin/python3
};

struct CollectResult {
  int runs = 0;
  int complete = 0;
};

// Reads DIR/sweep.json for the plan; throws core::InputError when DIR is no sweep.
// A figure failure is reported on stderr and does not fail the collect:
// the tables are already written.
CollectResult collect_sweep(const std::filesystem::path& dir, const CollectOptions& options);

}  // namespace gnep::cosim
