#include "runner/slurm.hpp"

#include "core/error.hpp"
#include "core/io.hpp"
#include "runner/process.hpp"

#include <fmt/format.h>

namespace gs::runner {

std::size_t slurm_points_per_task(const SweepPlan& plan) {
    if (plan.spec.slurm.contains("points_per_task"))
        return plan.spec.slurm["points_per_task"].get<std::size_t>();
    return std::max<std::size_t>(1, (plan.points.size() + 999) / 1000);
}

std::size_t slurm_task_count(std::size_t points, std::size_t per_task) {
    return (points + per_task - 1) / per_task;
}

std::pair<std::size_t, std::size_t> slurm_task_points(std::size_t task, std::size_t points,
                                                      std::size_t per_task) {
    const auto tasks = slurm_task_count(points, per_task);
    if (per_task == 0 || task >= tasks)
        throw InputError(
            fmt::format("--task {}: the sweep has tasks 0 to {} ({} points, {} per task)", task,
                        tasks == 0 ? 0 : tasks - 1, points, per_task));
    return {task * per_task, std::min(points, (task + 1) * per_task)};
}

namespace {
// #SBATCH lines are not parsed by a shell: paths with blanks cannot be given there.
void require_plain(const fs::path& p, const char* what) {
    const auto s = p.string();
    if (s.find_first_of(" \t\n'\"") != std::string::npos)
        throw InputError(fmt::format("--submit slurm: the {} path '{}' contains blanks or quotes, "
                                     "which #SBATCH lines cannot carry",
                                     what, s));
}
} // namespace

SlurmScripts slurm_scripts(const SweepPlan& plan, const fs::path& binary, const fs::path& out) {
    require_plain(out, "output");
    SlurmScripts s;
    s.per_task = slurm_points_per_task(plan);
    s.tasks = slurm_task_count(plan.points.size(), s.per_task);
    const auto& sl = plan.spec.slurm;
    std::string common;
    for (const char* k : {"partition", "account", "time", "mem"})
        if (sl.contains(k) && !sl[k].get<std::string>().empty())
            common += fmt::format("#SBATCH --{}={}\n", k, sl[k].get<std::string>());
    if (sl.contains("sbatch_args"))
        for (const auto& a : sl["sbatch_args"])
            common += "#SBATCH " + a.get<std::string>() + "\n";
    const auto cpus = sl.value("cpus_per_task", 1);
    const auto throttle = sl.value("max_parallel", 0);
    std::string sets; // the --set options of the submission, so that the tasks plan the same
    for (const auto& a : plan.spec.override_args)
        sets += " --set " + shell_quote(a);
    const std::string range =
        fmt::format("0-{}{}", s.tasks - 1, throttle > 0 ? fmt::format("%{}", throttle) : "");
    s.array = fmt::format(
        "#!/bin/bash\n"
        "# granshear sweep '{name}': {n} points, {per} per array task (docs/sweep.md).\n"
        "# Task k runs the points [k*{per}, (k+1)*{per}) of {out}/sweep.json; finished points\n"
        "# (same hash) are reused, so resubmitting reruns only what failed or is missing.\n"
        "#SBATCH --job-name=granshear-{name}\n"
        "#SBATCH --array={range}\n"
        "#SBATCH --ntasks={ranks}\n"
        "#SBATCH --cpus-per-task={cpus}\n"
        "#SBATCH --output={out}/slurm/task-%a.out\n"
        "{common}"
        "exec {bin} sweep {spec}{sets} --out {outq} --task \"$SLURM_ARRAY_TASK_ID\" "
        "--points-per-task {per} --jobs 1\n",
        fmt::arg("name", plan.spec.name), fmt::arg("n", plan.points.size()),
        fmt::arg("per", s.per_task), fmt::arg("out", out.string()), fmt::arg("range", range),
        fmt::arg("cpus", cpus), fmt::arg("common", common), fmt::arg("ranks", plan.spec.ranks),
        fmt::arg("bin", shell_quote(binary.string())),
        fmt::arg("spec", shell_quote(plan.spec.file.string())), fmt::arg("sets", sets),
        fmt::arg("outq", shell_quote(out.string())));
    s.collect = fmt::format(
        "#!/bin/bash\n"
        "# granshear sweep '{name}': the table, figures and report of {out}\n"
        "# once every array task has ended (dependency afterany).\n"
        "#SBATCH --job-name=granshear-{name}-collect\n"
        "#SBATCH --ntasks=1\n"
        "#SBATCH --cpus-per-task=1\n"
        "#SBATCH --output={out}/slurm/collect.out\n"
        "{common}"
        "exec {bin} sweep --collect {outq}\n",
        fmt::arg("name", plan.spec.name), fmt::arg("out", out.string()), fmt::arg("common", common),
        fmt::arg("bin", shell_quote(binary.string())), fmt::arg("outq", shell_quote(out.string())));
    return s;
}

namespace {
std::string sbatch(const Args& args, bool wait, int* exit_code) {
    Args a = {"sbatch", "--parsable"};
    if (wait) a.push_back("--wait");
    a.insert(a.end(), args.begin(), args.end());
    const auto r = run_captured(a, {}, true);
    if (!r.error.empty())
        throw InputError(fmt::format("--submit slurm: cannot run sbatch: {} (is Slurm installed? "
                                     "scripts/slurm-local.sh starts a one-node cluster)",
                                     r.error));
    // --parsable prints "jobid[;cluster]" first; --wait adds nothing on success
    std::string id = r.output.substr(0, r.output.find_first_of(";\n"));
    if (exit_code) *exit_code = r.exit_code;
    if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos ||
        (!wait && r.exit_code != 0)) {
        std::string line = "sbatch";
        for (std::size_t i = 1; i < a.size(); ++i) {
            line += ' ';
            line += shell_quote(a[i]);
        }
        throw InputError(
            fmt::format("--submit slurm: `{}` failed (exit {}): {}", line, r.exit_code, r.output));
    }
    return id;
}
} // namespace

SlurmSubmission submit_slurm(const SlurmScripts& s, const fs::path& out, bool wait,
                             const std::function<void(const std::string&)>& log) {
    const fs::path dir = out / "slurm";
    core::ensure_directory(dir);
    core::write_file_atomic(dir / "array.sbatch", s.array);
    core::write_file_atomic(dir / "collect.sbatch", s.collect);
    SlurmSubmission sub;
    sub.array_job = sbatch({(dir / "array.sbatch").string()}, false, nullptr);
    if (log)
        log(fmt::format("submitted array job {} ({} tasks, {} points each); the collect job "
                        "follows it (afterany){}",
                        sub.array_job, s.tasks, s.per_task, wait ? ", waiting for it" : ""));
    sub.collect_job =
        sbatch({"--dependency=afterany:" + sub.array_job, (dir / "collect.sbatch").string()}, wait,
               &sub.collect_exit_code);
    core::write_json_atomic(dir / "jobs.json", {{"array_job", sub.array_job},
                                                {"collect_job", sub.collect_job},
                                                {"tasks", s.tasks},
                                                {"points_per_task", s.per_task}});
    return sub;
}

} // namespace gs::runner
