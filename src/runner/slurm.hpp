#pragma once
// A sweep on a Slurm cluster (docs/sweep.md): one job array whose task k runs
// `granshear sweep SPEC --out DIR --task k` (a slice of the points), and a collect job after it
// (dependency afterany) that runs `granshear sweep --collect DIR`.  The scripts are written to
// DIR/slurm/ and submitted with sbatch; Slurm schedules, not granshear.
#include "runner/sweep_plan.hpp"

#include <filesystem>
#include <functional>
#include <string>
#include <utility>

namespace gs::runner {

// Points per array task: [slurm] points_per_task, or enough that the array has at most 1000
// tasks (Slurm's default MaxArraySize is 1001).
std::size_t slurm_points_per_task(const SweepPlan& plan);
std::size_t slurm_task_count(std::size_t points, std::size_t per_task);
// The points [first, last) of array task `task`; throws InputError when there is no such task.
std::pair<std::size_t, std::size_t> slurm_task_points(std::size_t task, std::size_t points,
                                                      std::size_t per_task);

struct SlurmScripts {
    std::string array;   // the sbatch --array script
    std::string collect; // the collect job's script
    std::size_t tasks = 0;
    std::size_t per_task = 0;
};
// `binary`, `spec` and `out` are absolute paths seen by the compute nodes (a shared file system).
SlurmScripts slurm_scripts(const SweepPlan& plan, const fs::path& binary, const fs::path& out);

struct SlurmSubmission {
    std::string array_job, collect_job;
    int collect_exit_code = -1; // with `wait`: sbatch --wait's exit code for the collect job
};
// Writes DIR/slurm/array.sbatch and collect.sbatch and submits both (`sbatch --parsable`; the
// collect job with --dependency=afterany:<array job>, and --wait when `wait`).  Throws
// InputError naming the command and its output when sbatch fails.
// `log` gets a line once the array job is submitted (before a --wait).
SlurmSubmission submit_slurm(const SlurmScripts& scripts, const fs::path& out, bool wait,
                             const std::function<void(const std::string&)>& log = {});

} // namespace gs::runner
