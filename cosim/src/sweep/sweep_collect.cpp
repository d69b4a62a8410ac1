#include "gnep/cosim/sweep/sweep_collect.h"

#include <iostream>

#include "gnep/cosim/output/atomic_file.h"
#include "gnep/cosim/sweep/process_pool.h"
#include "gnep/cosim/sweep/sweep_runs.h"
#include "gnep/cosim/sweep/sweep_table.h"

namespace gnep::cosim {
namespace {

void write_tables(const std::filesystem::path& dir, const std::vector<SweepRecord>& records) {
  const SweepTables tables = make_sweep_tables(records);
  write_file_atomically(dir / "table.md", tables.markdown);
  write_file_atomically(dir / "table.csv", tables.csv);
  if (!tables.groups_csv.empty()) {
    write_file_atomically(dir / "table_groups.csv", tables.groups_csv);
    std::cout << "sweep: wrote " << (dir / "table_groups.csv").string() << "\n";
  }
  std::cout << "sweep: wrote " << (dir / "table.md").string() << " and " << (dir / "table.csv").string() << "\n";
}

void draw_figures(const std::filesystem::path& dir, const std::string& scenario) {
  const ProcessSpec spec{{"/usr/bin/python3", std::string(GNEP_SOURCE_DIR) + "/tools/plot_figures.py", dir.string(),
                          "--scenario", scenario},
                         dir / "figures.log"};
  bool ok = false;
  try {
    ProcessPool(1).run(
        {spec}, [&](std::size_t, const ProcessOutcome& o) { ok = o.ok(); }, [] {});
  } catch (const std::exception& e) {
    std::cerr << "sweep: figures not drawn: " << e.what() << "\n";
    return;
  }
  std::cerr << (ok ? "sweep: figures in " : "sweep: figures failed, see ")
            << (ok ? (dir / "figures").string() : (dir / "figures.log").string()) << "\n";
}

}  // namespace

CollectResult collect_sweep(const std::filesystem::path& dir, const CollectOptions& options) {
  const std::vector<SweepJob> plan = make_sweep_plan(read_sweep_manifest(dir));
  const std::vector<SweepRecord> records = read_sweep_records(plan);
  write_tables(dir, records);
  if (options.figures && !plan.empty()) draw_figures(dir, figure_scenario(plan));
  CollectResult result;
  result.runs = static_cast<int>(records.size());
  result.complete = result.runs - static_cast<int>(incomplete_runs(records).size());
  return result;
}

}  // namespace gnep::cosim
