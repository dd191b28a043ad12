#pragma once
// The plan of a parameter study (`granshear sweep SPEC`, docs/sweep.md): the SPEC file read and
// checked, its axes expanded into points, each point's configuration written out as TOML text.
// Machinery only: the sweep does not know what the keys mean.  A key of an alternative group
// (contact.eta_n or contact.e_bar, declared beside the DEM's configuration reader) replaces the
// other members of its group in the base configuration.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>
#include <toml++/toml.h>

namespace gs::runner {

namespace fs = std::filesystem;
using json = nlohmann::json;

// One axis: a configuration key and its values.  Axes with the same `zip` label vary together
// (equal lengths); different labels (and unlabelled axes) are crossed.
struct SweepAxis {
    std::string key;  // dotted configuration key, e.g. "contact.e_bar"
    std::string name; // column and directory label (default: the key's last part)
    std::string zip;  // empty: an axis of its own
    toml::array values;
};

// An axis set: its points are the cross product of its (zipped groups of) axes and its seeds.
struct SweepStudy {
    std::string name;
    std::string description;
    toml::table set; // fixed settings of its points (over the sweep's): "a.b" -> value (flat)
    std::vector<SweepAxis> axes;
    std::vector<std::int64_t> seeds;
};

// A follow-on stage of every point ([[sweep.then]]): `granshear <command>` run after the point's
// own command succeeded, into POINT/<name>.  With the point's configuration (the same
// points/<stage>.toml) unless an argument holds "{point}", which stands for the point's run
// directory (then no configuration is passed: `granshear audit {point}`).
struct SweepThen {
    std::string name; // directory below the point's run directory; column prefix "<name>:"
    std::string command;
    std::vector<std::string> args;
    bool takes_point = false;            // an argument holds "{point}": no configuration
    std::string output = "summary.json"; // the file a finished run of it leaves (reuse)
};

// "{point}" replaced by `dir` in every argument.
std::vector<std::string> then_arguments(const SweepThen& t, const std::string& dir);

struct SweepSpec {
    fs::path file; // the SPEC file (absolute)
    std::string text;
    std::string name;
    std::string description;
    std::string command = "dem";
    fs::path base;                 // the base configuration (absolute)
    std::vector<std::string> args; // extra arguments of the command
    std::string seed_key = "run.seed";
    toml::table set;
    // `granshear sweep --set key=value`: over every study's settings (not over an axis)
    toml::table overrides;
    std::vector<std::string> override_args; // as given, for the Slurm array script
    std::vector<SweepStudy> studies;
    std::vector<SweepThen> then;   // [[sweep.then]], in their order
    json collect = json::object(); // [collect]: passed to the analysis
    json slurm = json::object();   // [slurm]: partition, time, ...
    // [sweep] ranks: MPI ranks of each point (`mpirun -np ranks granshear dem`, Slurm
    // --ntasks; docs/mpi.md).  The results do not depend on it: the point's hash leaves it out.
    int ranks = 1;
};

struct SweepPoint {
    std::string study;
    std::string name;  // directory below runs/<study>/: "nu_bar=0.05,e_bar=0.7,seed=1"
    std::string stage; // study + "/" + name
    json parameters = json::object(); // axis name -> value (seed included)
    json axis_keys = json::object();  // axis name -> configuration key
    json settings = json::object();   // every key the sweep set -> value
    json replaced = json::object();   // key removed from the base -> its old value and why
    std::string config_text;          // the point's configuration (TOML)
};

struct SweepPlan {
    SweepSpec spec;
    std::vector<SweepPoint> points;
    std::string hash; // over the command, arguments and every point's name and configuration
    json to_json() const;
};

// Keys of which a configuration gives at most one (e.g. {"contact.eta_n", "contact.e_bar"}).
using AlternativeKeys = std::vector<std::vector<std::string>>;

// Reads SPEC; throws InputError "SPEC: <where>: <reason>" naming the key, axis or value.
SweepSpec read_sweep_spec(const fs::path& file);
SweepSpec parse_sweep_spec(std::string_view text, const fs::path& file);

// Adds a "key=value" (value: TOML, or a bare word taken as a string) to spec.overrides; throws
// InputError naming the assignment when it is malformed.
void add_sweep_override(SweepSpec& spec, const std::string& assignment);

// Expands the axes into points; `defaults` are settings of every point unless the spec sets the
// key (the CLI's run.threads = 1 for dem).  Throws InputError (an unreadable base, duplicate
// point names, too many points).
SweepPlan expand_sweep(const SweepSpec& spec, const AlternativeKeys& alternatives,
                       const toml::table& defaults = {});

// A value as it appears in a directory name and in messages: 0.05, 3000, true, "lazy" as
// lazy; arrays and strings with other characters as h<8 hex digits of their text>.
std::string value_label(const toml::node& v);
// A value as TOML text (for messages): 0.05, "high", [1, 2].
std::string value_text(const toml::node& v);
json to_json(const toml::node& v);

} // namespace gs::runner
