#pragma once
// `gnep-cosim sweep --engine slurm`: the sweep's runs as a Slurm job array,
// one task per run without a complete result, and a collect job after it
// that writes the tables and figures. Runs write the same run directories
// as the local engine, on a filesystem the cluster shares.
#include <string>
#include <vector>

#include "gnep/core/command_line.h"
#include "gnep/cosim/sweep/slurm_scripts.h"
#include "gnep/cosim/sweep/sweep_plan.h"

namespace gnep::cosim {

// The --slurm-* options and --wait, for the sweep command's table.
const std::vector<core::OptionSpec>& slurm_option_specs();
// Throws core::InputError for a malformed value.
SlurmOptions parse_slurm_options(const core::ParsedOptions& parsed);
// A Slurm engine needs an absolute sweep folder that #SBATCH lines can hold.
void check_slurm_sweep_dir(const std::filesystem::path& dir);

// Submits the incomplete runs of `plan` (options.out_dir absolute); prints
// the job ids and how to follow them, or, with options.wait, follows them
// with the local engine's progress line. Exit status as the local engine's
// (with --wait) or 0 once submitted.
int run_sweep_on_slurm(const SweepOptions& options, const std::vector<SweepJob>& plan, const SlurmOptions& slurm,
                       bool figures);

}  // namespace gnep::cosim
