#pragma once
// The run driver (docs/dem.md, "Runs"): a DEM run into a directory, as `granshear dem` and the
// Python module do it.  The simulation, its observer (run/observer.hpp), the snapshots, the
// run checkpoints (the engine state, the observer's and how far each file was written: a
// resumed run writes the same bytes as an uninterrupted one), the blow-up check and
// summary.json.  The caller parses the configuration and prepares the directory; signals are
// the caller's too (a stop callback asked at every chunk).
#include "dem/simulation.hpp"
#include "driver/observer.hpp"
#include "driver/run_control.hpp"

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

namespace gs::driver {

class DemRun {
  public:
    enum class Outcome {
        finished,    // t_end reached (call finish())
        paused,      // run_until's time reached
        blew_up,     // problem() says why; the outputs so far are kept
        interrupted, // stop() answered true: a checkpoint was written
    };

    // A new run into `out` (prepared by the caller).  config_text: the canonical configuration,
    // kept in the checkpoints.  theory: what a box's summary compares with (observer.hpp).
    // Throws std::invalid_argument (parameters, placement).
    DemRun(std::string config_text, const dem::DemParams& params, const DemRunControl& rc,
           const BoxTheory& theory, std::filesystem::path out);
    // The configuration stored in DIR/checkpoint.bin (to be parsed by the caller), and the run
    // resumed from it.  Throw std::invalid_argument naming the file for a missing, truncated,
    // corrupted or foreign checkpoint.
    static std::string checkpointed_config(const std::filesystem::path& dir);
    static std::unique_ptr<DemRun> resume(const std::filesystem::path& dir,
                                          const dem::DemParams& params, const DemRunControl& rc,
                                          const BoxTheory& theory);

    // Advances to t_end (or, run_until, to the step of time t), writing the outputs as they
    // fall due, in chunks of at most 2500 steps; after each chunk stop() is asked, and
    // progress(t, t_end) told.  interrupt_at >= 0: act as if stop() answered true there
    // (testing aid).
    Outcome run(const std::function<bool()>& stop = {},
                const std::function<void(double, double)>& progress = {}, double interrupt_at = -1);
    Outcome run_until(double t, const std::function<bool()>& stop = {},
                      const std::function<void(double, double)>& progress = {});
    // After `finished`: the remaining files and summary.json; the checkpoint removed.
    void finish();

    // A run on several ranks (docs/mpi.md, "Runs"): the system advances there (advance), and
    // the simulation this driver observes and checkpoints is the whole state, gathered after
    // each chunk: the files are those of one process.
    struct Ranks {
        int count = 1;
        std::function<void(std::int64_t)> advance;
        std::function<std::vector<std::uint8_t>()> gather;
        std::function<void()> clear_max_overlap;
        std::function<void()> take_wall_sums; // (the observer took the gathered ones)
    };
    void run_on_ranks(Ranks r) { ranks_ = std::move(r); }

    const dem::Simulation& simulation() const { return *sim_; }
    dem::Simulation& simulation() { return *sim_; }
    const DemRunControl& control() const { return rc_; }
    const std::string& problem() const { return problem_; }
    // The content of summary.json (also written by finish()).
    nlohmann::json summary() const;
    void write_checkpoint();

  private:
    DemRun() = default;
    Outcome advance_to(std::int64_t target_step, const std::function<bool()>& stop,
                       const std::function<void(double, double)>& progress, double interrupt_at);
    void write_snapshot(double t);

    std::string config_text_;
    dem::DemParams params_;
    DemRunControl rc_;
    std::filesystem::path out_;
    std::unique_ptr<dem::Simulation> sim_;
    std::unique_ptr<RunObserver> observer_;
    std::vector<std::int64_t> snapshot_steps_; // sorted
    std::size_t next_snap_ = 0;
    double advance_seconds_ = 0, wall_seconds_ = 0;
    double max_overlap_ = 0; // over the run
    std::string problem_;
    Ranks ranks_;
};

} // namespace gs::driver
