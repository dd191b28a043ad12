#include "runner/sweep_plan.hpp"

#include "core/config.hpp"
#include "core/error.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include <fmt/format.h>

namespace gs::runner {

namespace {

constexpr std::size_t kMaxPoints = 100000;
constexpr std::size_t kMaxAxisValues = 10000;

struct SpecError {
    std::string spec;
    [[noreturn]] void operator()(const std::string& where, const std::string& reason) const {
        throw InputError(fmt::format("{}: {}: {}", spec, where, reason));
    }
};

const char* type_name(const toml::node& n) {
    switch (n.type()) {
    case toml::node_type::string:
        return "a string";
    case toml::node_type::integer:
        return "an integer";
    case toml::node_type::floating_point:
        return "a number";
    case toml::node_type::boolean:
        return "a boolean";
    case toml::node_type::array:
        return "an array";
    case toml::node_type::table:
        return "a table";
    default:
        return "a date/time";
    }
}

void check_keys(const toml::table& t, const std::string& where,
                const std::vector<std::string>& allowed, const SpecError& fail) {
    for (auto&& [k, v] : t) {
        const std::string key(k.str());
        bool ok = false;
        for (const auto& a : allowed)
            ok = ok || a == key;
        if (!ok) {
            std::string list;
            for (const auto& a : allowed)
                list += (list.empty() ? "" : ", ") + a;
            fail(where, fmt::format("unknown key '{}' (known: {})", key, list));
        }
    }
}

std::string get_string(const toml::table& t, const std::string& key, const std::string& where,
                       const std::string& fallback, const SpecError& fail) {
    const auto* n = t.get(key);
    if (!n) return fallback;
    if (auto s = n->value_exact<std::string>()) return *s;
    fail(where, fmt::format("'{}' must be a string, got {}", key, type_name(*n)));
}

std::vector<std::string> get_strings(const toml::table& t, const std::string& key,
                                     const std::string& where, const SpecError& fail) {
    std::vector<std::string> out;
    const auto* n = t.get(key);
    if (!n) return out;
    const auto* a = n->as_array();
    if (!a)
        fail(where, fmt::format("'{}' must be an array of strings, got {}", key, type_name(*n)));
    for (const auto& el : *a) {
        auto s = el.value_exact<std::string>();
        if (!s)
            fail(where, fmt::format("'{}': elements must be strings, got {}", key, type_name(el)));
        out.push_back(*s);
    }
    return out;
}

std::vector<std::int64_t> get_seeds(const toml::table& t, const std::string& where,
                                    const SpecError& fail) {
    std::vector<std::int64_t> out;
    const auto* n = t.get("seeds");
    if (!n) return out;
    const auto* a = n->as_array();
    if (!a) fail(where, fmt::format("'seeds' must be an array of integers, got {}", type_name(*n)));
    if (a->empty()) fail(where, "'seeds' is empty (leave it out for no seed axis)");
    std::set<std::int64_t> seen;
    for (const auto& el : *a) {
        auto s = el.value_exact<std::int64_t>();
        if (!s || *s < 0)
            fail(where, fmt::format("'seeds': {} is not a non-negative integer", value_text(el)));
        if (!seen.insert(*s).second) fail(where, fmt::format("'seeds': {} twice", *s));
        out.push_back(*s);
    }
    return out;
}

// A table of settings flattened to dotted keys: {"run": {"t_end": 1}} and {"run.t_end" = 1}
// both give "run.t_end".
void flatten(const toml::table& t, const std::string& prefix, toml::table& out,
             const std::string& where, const SpecError& fail) {
    for (auto&& [k, v] : t) {
        const std::string key =
            prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
        if (const auto* sub = v.as_table()) {
            flatten(*sub, key, out, where, fail);
            continue;
        }
        if (out.contains(key)) fail(where, fmt::format("'{}' set twice", key));
        out.insert(key, v);
    }
}

toml::table get_set(const toml::table& t, const std::string& where, const SpecError& fail) {
    toml::table out;
    const auto* n = t.get("set");
    if (!n) return out;
    const auto* s = n->as_table();
    if (!s) fail(where, fmt::format("'set' must be a table of settings, got {}", type_name(*n)));
    flatten(*s, "", out, where + ".set", fail);
    return out;
}

double number_of(const toml::node& n, const std::string& where, const SpecError& fail) {
    if (auto i = n.value_exact<std::int64_t>()) return static_cast<double>(*i);
    if (auto d = n.value_exact<double>())
        if (std::isfinite(*d)) return *d;
    fail(where, fmt::format("{} is not a finite number", value_text(n)));
}

// 12 significant digits: 0.1 + 2 * 0.1 is 0.3, not 0.30000000000000004.
double clean(double v) {
    return std::stod(fmt::format("{:.12g}", v));
}

toml::array axis_values(const toml::table& t, const std::string& where, const SpecError& fail) {
    int forms = 0;
    for (const char* f : {"values", "range", "linspace", "logspace"})
        forms += t.contains(f);
    if (forms != 1)
        fail(where, "give exactly one of 'values', 'range' (start, stop, step), 'linspace' or "
                    "'logspace' (start, stop, count)");
    if (const auto* n = t.get("values")) {
        const auto* a = n->as_array();
        if (!a) fail(where, fmt::format("'values' must be an array, got {}", type_name(*n)));
        if (a->empty()) fail(where, "no values (the axis is empty)");
        for (const auto& el : *a)
            if (el.is_table())
                fail(where, "a value is a table (values are numbers, booleans, strings or arrays)");
        return *a;
    }
    const char* form = t.contains("range")      ? "range"
                       : t.contains("linspace") ? "linspace"
                                                : "logspace";
    const auto* a = t.get(form)->as_array();
    if (!a || a->size() != 3)
        fail(where, fmt::format("'{}' must be an array of three numbers", form));
    const double x0 = number_of((*a)[0], where, fail), x1 = number_of((*a)[1], where, fail);
    toml::array out;
    if (std::string(form) == "range") {
        const double step = number_of((*a)[2], where, fail);
        const bool ints = (*a)[0].is_integer() && (*a)[1].is_integer() && (*a)[2].is_integer();
        if (!(step != 0) || (x1 - x0) / step < 0)
            fail(where, fmt::format("range [{}, {}, {}]: the step does not lead from start to stop",
                                    x0, x1, step));
        const double n = std::floor((x1 - x0) / step + 1e-9) + 1;
        if (n > kMaxAxisValues)
            fail(where, fmt::format("range gives {} values (at most {})", n, kMaxAxisValues));
        for (int k = 0; k < static_cast<int>(n); ++k) {
            const double v = x0 + k * step;
            if (ints)
                out.push_back(static_cast<std::int64_t>(std::llround(v)));
            else
                out.push_back(clean(v));
        }
        return out;
    }
    const auto count = (*a)[2].value_exact<std::int64_t>();
    if (!count || *count < 1 || *count > static_cast<std::int64_t>(kMaxAxisValues))
        fail(where,
             fmt::format("'{}': the count must be an integer in [1, {}]", form, kMaxAxisValues));
    const bool log = std::string(form) == "logspace";
    if (log && !(x0 > 0 && x1 > 0)) fail(where, "logspace: start and stop must be positive");
    for (std::int64_t k = 0; k < *count; ++k) {
        const double f = *count == 1 ? 0.0 : double(k) / double(*count - 1);
        out.push_back(clean(log ? x0 * std::pow(x1 / x0, f) : x0 + f * (x1 - x0)));
    }
    return out;
}

bool valid_name(const std::string& s) {
    if (s.empty() || s.size() > 64 || s[0] == '.') return false;
    for (char c : s)
        if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.'))
            return false;
    return true;
}

SweepStudy read_study(const toml::table& t, const std::string& default_name, const SweepSpec& spec,
                      const SpecError& fail, bool top_level) {
    SweepStudy st;
    st.name = top_level ? default_name : get_string(t, "name", "[[study]]", default_name, fail);
    const std::string where = "study '" + st.name + "'";
    if (!top_level) check_keys(t, where, {"name", "description", "set", "seeds", "axis"}, fail);
    if (!valid_name(st.name))
        fail(where, fmt::format("name '{}': use letters, digits, '_', '-' and '.'", st.name));
    if (!top_level) {
        st.description = get_string(t, "description", where, "", fail);
        st.set = get_set(t, where, fail);
        st.seeds = get_seeds(t, where, fail);
    }
    const auto* axes = t.get("axis");
    if (axes) {
        const auto* arr = axes->as_array();
        if (!arr || !arr->is_array_of_tables())
            fail(where, "'axis' must be a list of tables ([[study.axis]] or [[axis]])");
        std::set<std::string> keys, names;
        for (const auto& el : *arr) {
            const auto& at = *el.as_table();
            SweepAxis ax;
            ax.key = get_string(at, "key", where + ", axis", "", fail);
            if (ax.key.empty()) fail(where + ", axis", "'key' (the configuration key) is required");
            const std::string aw = fmt::format("{}, axis '{}'", where, ax.key);
            check_keys(at, aw, {"key", "name", "zip", "values", "range", "linspace", "logspace"},
                       fail);
            if (ax.key == spec.seed_key) fail(aw, "the seed key: give the seeds with 'seeds'");
            ax.name = get_string(at, "name", aw, ax.key.substr(ax.key.rfind('.') + 1), fail);
            if (!valid_name(ax.name) || ax.name == "seed")
                fail(aw, fmt::format("name '{}': use letters, digits, '_', '-' and '.' (not "
                                     "'seed')",
                                     ax.name));
            ax.zip = get_string(at, "zip", aw, "", fail);
            ax.values = axis_values(at, aw, fail);
            std::set<std::string> seen;
            for (const auto& v : ax.values)
                if (!seen.insert(value_text(v)).second)
                    fail(aw, fmt::format("value {} twice", value_text(v)));
            if (!keys.insert(ax.key).second) fail(aw, "the key has two axes in this study");
            if (!names.insert(ax.name).second)
                fail(aw, fmt::format("two axes are named '{}' (give one a 'name')", ax.name));
            st.axes.push_back(std::move(ax));
        }
    }
    // zipped axes have equal lengths
    std::map<std::string, const SweepAxis*> zips;
    for (const auto& ax : st.axes) {
        if (ax.zip.empty()) continue;
        auto [it, fresh] = zips.emplace(ax.zip, &ax);
        if (!fresh && it->second->values.size() != ax.values.size())
            fail(where,
                 fmt::format("zip '{}': axis '{}' has {} values, axis '{}' has {}", ax.zip,
                             it->second->key, it->second->values.size(), ax.key, ax.values.size()));
    }
    return st;
}

void set_dotted(toml::table& root, const std::string& key, const toml::node& value,
                const std::string& where, const SpecError& fail) {
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
        const auto dot = key.find('.', start);
        parts.push_back(
            key.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
        if (dot == std::string::npos) break;
        start = dot + 1;
    }
    toml::table* t = &root;
    for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
        if (parts[i].empty()) fail(where, fmt::format("key '{}': empty part", key));
        auto* n = t->get(parts[i]);
        if (!n) {
            t->insert(parts[i], toml::table{});
            n = t->get(parts[i]);
        }
        t = n->as_table();
        if (!t)
            fail(where, fmt::format("key '{}': '{}' is not a table in the base", key, parts[i]));
    }
    if (parts.back().empty()) fail(where, fmt::format("key '{}': empty part", key));
    t->insert_or_assign(parts.back(), value);
}

const toml::node* get_dotted(const toml::table& root, const std::string& key) {
    return root.at_path(key).node();
}

bool erase_dotted(toml::table& root, const std::string& key) {
    const auto dot = key.rfind('.');
    toml::table* t = &root;
    if (dot != std::string::npos) {
        auto* n = root.at_path(key.substr(0, dot)).node();
        t = n ? n->as_table() : nullptr;
        if (!t) return false;
    }
    return t->erase(key.substr(dot == std::string::npos ? 0 : dot + 1)) > 0;
}

// [collect.stability]: the linear-stability boundaries drawn over a study's map of the area
// fraction and the contact law's e_bar (and its friction, one panel per value).  The collect
// step runs `granshear stability CONFIG ARGS` once; the study names its axes by their keys.
json read_stability_overlay(const toml::node& n, const SweepSpec& spec, const SpecError& fail) {
    const std::string where = "[collect.stability]";
    if (!n.is_table()) fail(where, "must be a table (study, config, args)");
    const auto& t = *n.as_table();
    check_keys(t, where, {"study", "config", "args"}, fail);
    const std::string study = get_string(t, "study", where, "", fail);
    if (study.empty()) fail(where, "'study' (the study whose phase map it overlays) is required");
    const auto st = std::find_if(spec.studies.begin(), spec.studies.end(),
                                 [&](const SweepStudy& s) { return s.name == study; });
    if (st == spec.studies.end()) fail(where, fmt::format("study '{}': no such study", study));
    auto axis_of = [&](const std::string& key) -> std::string {
        for (const auto& ax : st->axes)
            if (ax.key == key) return ax.name;
        return "";
    };
    json j;
    j["study"] = study;
    j["x"] = axis_of("system.area_fraction");
    j["y"] = axis_of("contact.e_bar");
    j["panel"] = axis_of("contact.mu");
    for (const auto& [axis, key] :
         {std::pair{"x", "system.area_fraction"}, std::pair{"y", "contact.e_bar"}})
        if (j[axis].get<std::string>().empty())
            fail(where, fmt::format("study '{}' has no axis over '{}' (the overlay maps the "
                                    "area fraction against the contact law's e_bar)",
                                    study, key));
    const std::string config = get_string(t, "config", where, "", fail);
    fs::path cfg = config.empty() ? spec.base
                   : fs::path(config).is_absolute()
                       ? fs::path(config)
                       : (spec.file.parent_path() / config).lexically_normal();
    if (!fs::is_regular_file(cfg))
        fail(where, fmt::format("config '{}': no such file ({})", config, cfg.string()));
    j["config"] = cfg.string();
    json args = json::array();
    if (t.contains("args")) {
        for (const auto& a : get_strings(t, "args", where, fail)) {
            if (a == "--out" || a == "-o" || a == "--force" || a == "-q" || a == "--quiet")
                fail(where, fmt::format("args: '{}' is the sweep's", a));
            args.push_back(a);
        }
    } else {
        args = {"--quick", "--no-plot"};
    }
    j["args"] = args;
    return j;
}

// [[sweep.then]]: the follow-on stages of every point.
std::vector<SweepThen> read_then_stages(const toml::table& sweep, const SpecError& fail) {
    std::vector<SweepThen> out;
    const auto* n = sweep.get("then");
    if (!n) return out;
    const auto* arr = n->as_array();
    if (!arr || !arr->is_array_of_tables())
        fail("[sweep]", "'then' must be [[sweep.then]] tables (name, command, args, output)");
    std::set<std::string> names;
    int k = 0;
    for (const auto& el : *arr) {
        const auto& t = *el.as_table();
        const std::string where0 = fmt::format("[[sweep.then]] #{}", ++k);
        check_keys(t, where0, {"name", "command", "args", "output"}, fail);
        SweepThen th;
        th.name = get_string(t, "name", where0, "", fail);
        if (th.name.empty())
            fail(where0, "'name' (its directory below the point's run directory) is required");
        if (!valid_name(th.name))
            fail(where0, fmt::format("name '{}': use letters, digits, '_', '-' and '.'", th.name));
        const std::string where = fmt::format("[[sweep.then]] '{}'", th.name);
        if (!names.insert(th.name).second) fail(where, "two follow-on stages have this name");
        // the stage starts from an emptied directory POINT/<name>: never one the point writes
        for (const char* own : {"profiles", "fields", "snapshots", "movie", "figures"})
            if (th.name == own)
                fail(where, fmt::format("name '{}' is a directory the point's own command writes "
                                        "(its outputs would be removed)",
                                        th.name));
        th.command = get_string(t, "command", where, "", fail);
        if (th.command.empty())
            fail(where, "'command' (the granshear command it runs) is required");
        if (!valid_name(th.command)) fail(where, fmt::format("command '{}'", th.command));
        th.args = get_strings(t, "args", where, fail);
        for (const auto& a : th.args) {
            if (a == "--out" || a == "-o" || a == "--force" || a == "-q" || a == "--quiet" ||
                a == "--resume")
                fail(where, fmt::format("args: '{}' is the sweep's (the stage runs with --out "
                                        "POINT/{} --force -q)",
                                        a, th.name));
            th.takes_point = th.takes_point || a.find("{point}") != std::string::npos;
        }
        th.output = get_string(t, "output", where, "summary.json", fail);
        if (th.output.empty() || th.output.find("..") != std::string::npos ||
            fs::path(th.output).is_absolute())
            fail(where,
                 fmt::format("output '{}': a file name inside the stage's directory", th.output));
        out.push_back(std::move(th));
    }
    return out;
}

} // namespace

std::vector<std::string> then_arguments(const SweepThen& t, const std::string& dir) {
    std::vector<std::string> out;
    for (auto a : t.args) {
        for (std::size_t p = a.find("{point}"); p != std::string::npos;
             p = a.find("{point}", p + dir.size()))
            a.replace(p, 7, dir);
        out.push_back(std::move(a));
    }
    return out;
}

std::string value_text(const toml::node& v) {
    return to_json(v).dump();
}

std::string value_label(const toml::node& v) {
    if (auto i = v.value_exact<std::int64_t>()) return std::to_string(*i);
    if (auto d = v.value_exact<double>()) return fmt::format("{}", *d);
    if (auto b = v.value_exact<bool>()) return *b ? "true" : "false";
    if (auto s = v.value_exact<std::string>())
        if (valid_name(*s) && s->size() <= 32) return *s;
    return "h" + core::hash_hex(value_text(v)).substr(0, 8);
}

json to_json(const toml::node& v) {
    if (auto i = v.value_exact<std::int64_t>()) return *i;
    if (auto d = v.value_exact<double>()) return *d;
    if (auto b = v.value_exact<bool>()) return *b;
    if (auto s = v.value_exact<std::string>()) return *s;
    if (const auto* a = v.as_array()) {
        json out = json::array();
        for (const auto& el : *a)
            out.push_back(to_json(el));
        return out;
    }
    return value_text(v);
}

SweepSpec read_sweep_spec(const fs::path& file) {
    std::error_code ec;
    if (fs::is_directory(file, ec))
        throw InputError(
            fmt::format("{}: is a directory, not a sweep specification", file.string()));
    std::ifstream in(file, std::ios::binary);
    if (!in)
        throw InputError(fmt::format("{}: cannot open the sweep specification", file.string()));
    std::ostringstream ss;
    ss << in.rdbuf();
    return parse_sweep_spec(ss.str(), fs::absolute(file));
}

SweepSpec parse_sweep_spec(std::string_view text, const fs::path& file) {
    SweepSpec spec;
    spec.file = file;
    spec.text = std::string(text);
    const SpecError fail{file.string()};
    toml::table root;
    try {
        root = toml::parse(text, file.string());
    } catch (const toml::parse_error& e) {
        const auto& b = e.source().begin;
        throw InputError(fmt::format("{}:{}:{}: invalid TOML: {}", file.string(), b.line, b.column,
                                     std::string(e.description())));
    }
    check_keys(root, "top level", {"sweep", "collect", "slurm", "study", "axis"}, fail);
    const auto* sw = root.get("sweep");
    if (!sw || !sw->is_table())
        fail("top level", "a [sweep] table (base, command, ...) is required");
    const auto& s = *sw->as_table();
    check_keys(s, "[sweep]",
               {"name", "description", "command", "base", "args", "seeds", "seed_key", "set",
                "then", "ranks"},
               fail);
    spec.name = get_string(s, "name", "[sweep]", file.stem().string(), fail);
    if (!valid_name(spec.name))
        fail("[sweep]", fmt::format("name '{}': use letters, digits, '_', '-' and '.'", spec.name));
    spec.description = get_string(s, "description", "[sweep]", "", fail);
    spec.command = get_string(s, "command", "[sweep]", "dem", fail);
    if (!valid_name(spec.command)) fail("[sweep]", fmt::format("command '{}'", spec.command));
    if (const auto* r = s.get("ranks")) {
        const auto v = r->value_exact<std::int64_t>();
        if (!v || *v < 1 || *v > 4096)
            fail("[sweep]",
                 fmt::format("'ranks' must be an integer in [1, 4096], got {}", value_text(*r)));
        else if (spec.command != "dem")
            fail("[sweep]", fmt::format("'ranks' = {}: only `granshear dem` runs on several "
                                        "ranks (command = \"{}\")",
                                        *v, spec.command));
        else
            spec.ranks = static_cast<int>(*v);
    }
    const std::string base = get_string(s, "base", "[sweep]", "", fail);
    if (base.empty()) fail("[sweep]", "'base' (the base configuration file) is required");
    spec.base = fs::path(base).is_absolute() ? fs::path(base) : file.parent_path() / base;
    spec.base = spec.base.lexically_normal();
    if (!fs::is_regular_file(spec.base))
        fail("[sweep]", fmt::format("base '{}': no such file ({})", base, spec.base.string()));
    spec.args = get_strings(s, "args", "[sweep]", fail);
    for (const auto& a : spec.args)
        if (a == "--out" || a == "-o" || a == "--set" || a == "--force" || a == "--resume")
            fail("[sweep]", fmt::format("args: '{}' is the sweep's (use 'set' for settings)", a));
    spec.seed_key = get_string(s, "seed_key", "[sweep]", "run.seed", fail);
    spec.then = read_then_stages(s, fail);
    spec.set = get_set(s, "[sweep]", fail);
    const auto sweep_seeds = get_seeds(s, "[sweep]", fail);

    if (const auto* c = root.get("collect")) {
        if (!c->is_table()) fail("[collect]", "must be a table");
        const auto& ct = *c->as_table();
        check_keys(ct, "[collect]", {"results", "figures", "cluster_times", "stability"}, fail);
        spec.collect["results"] = get_strings(ct, "results", "[collect]", fail);
        spec.collect["figures"] = get_strings(ct, "figures", "[collect]", fail);
        if (const auto* n = ct.get("cluster_times")) {
            const auto* a = n->as_array();
            if (!a || a->empty())
                fail("[collect]", "'cluster_times' must be a non-empty array of times");
            json times = json::array();
            for (const auto& el : *a)
                times.push_back(number_of(el, "[collect] cluster_times", fail));
            spec.collect["cluster_times"] = times;
        }
    }
    if (const auto* c = root.get("slurm")) {
        if (!c->is_table()) fail("[slurm]", "must be a table");
        const auto& st = *c->as_table();
        check_keys(st, "[slurm]",
                   {"partition", "account", "time", "mem", "cpus_per_task", "points_per_task",
                    "max_parallel", "sbatch_args"},
                   fail);
        for (const char* k : {"partition", "account", "time", "mem"})
            if (st.contains(k)) spec.slurm[k] = get_string(st, k, "[slurm]", "", fail);
        for (const char* k : {"cpus_per_task", "points_per_task", "max_parallel"})
            if (const auto* n = st.get(k)) {
                auto v = n->value_exact<std::int64_t>();
                if (!v || *v < (std::string(k) == "max_parallel" ? 0 : 1) || *v > 100000)
                    fail("[slurm]",
                         fmt::format("'{}' must be a positive integer, got {}", k, value_text(*n)));
                spec.slurm[k] = *v;
            }
        spec.slurm["sbatch_args"] = get_strings(st, "sbatch_args", "[slurm]", fail);
    }

    const auto* studies = root.get("study");
    if (studies && root.contains("axis"))
        fail("top level", "give either [[axis]] (one study) or [[study]] tables, not both");
    if (studies) {
        const auto* arr = studies->as_array();
        if (!arr || !arr->is_array_of_tables())
            fail("top level", "'study' must be [[study]] tables");
        std::set<std::string> names;
        int k = 0;
        for (const auto& el : *arr) {
            auto st = read_study(*el.as_table(), fmt::format("study{}", k++), spec, fail, false);
            if (!names.insert(st.name).second)
                fail("[[study]]", fmt::format("two studies are named '{}'", st.name));
            if (st.seeds.empty()) st.seeds = sweep_seeds;
            spec.studies.push_back(std::move(st));
        }
    } else {
        auto st = read_study(root, spec.name, spec, fail, true);
        st.seeds = sweep_seeds;
        spec.studies.push_back(std::move(st));
    }
    if (const auto* c = root.get("collect"))
        if (const auto* n = c->as_table()->get("stability"))
            spec.collect["stability"] = read_stability_overlay(*n, spec, fail);
    return spec;
}

void add_sweep_override(SweepSpec& spec, const std::string& assignment) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos || eq == 0)
        throw InputError(fmt::format("--set '{}': expected KEY=VALUE", assignment));
    std::string key = assignment.substr(0, eq);
    while (!key.empty() && key.back() == ' ')
        key.pop_back();
    toml::table parsed;
    try {
        parsed = toml::parse("v = " + assignment.substr(eq + 1));
    } catch (const toml::parse_error&) {
        parsed = toml::table{{"v", assignment.substr(eq + 1)}};
    }
    for (const auto& st : spec.studies)
        for (const auto& ax : st.axes)
            if (ax.key == key)
                throw InputError(fmt::format("--set '{}': '{}' is an axis of study '{}'",
                                             assignment, key, st.name));
    if (key == spec.seed_key && !spec.studies.empty() && !spec.studies.front().seeds.empty())
        throw InputError(fmt::format("--set '{}': the seeds are the SPEC's", assignment));
    spec.overrides.insert_or_assign(key, *parsed.get("v"));
    spec.override_args.push_back(assignment);
}

SweepPlan expand_sweep(const SweepSpec& spec, const AlternativeKeys& alternatives,
                       const toml::table& defaults) {
    SweepPlan plan;
    plan.spec = spec;
    const SpecError fail{spec.file.string()};
    toml::table base;
    try {
        base = toml::parse_file(spec.base.string());
    } catch (const toml::parse_error& e) {
        const auto& b = e.source().begin;
        throw InputError(fmt::format("{}:{}:{}: invalid TOML: {}", spec.base.string(), b.line,
                                     b.column, std::string(e.description())));
    }
    std::set<std::string> stages;
    for (const auto& st : spec.studies) {
        // zipped groups in the order of their first axis; each group is crossed with the others
        std::vector<std::vector<const SweepAxis*>> groups;
        std::map<std::string, std::size_t> group_of;
        for (const auto& ax : st.axes) {
            if (!ax.zip.empty() && group_of.count(ax.zip)) {
                groups[group_of[ax.zip]].push_back(&ax);
                continue;
            }
            if (!ax.zip.empty()) group_of[ax.zip] = groups.size();
            groups.push_back({&ax});
        }
        std::size_t count = std::max<std::size_t>(1, st.seeds.size());
        for (const auto& g : groups) {
            count *= g.front()->values.size();
            if (count > kMaxPoints)
                fail(fmt::format("study '{}'", st.name),
                     fmt::format("more than {} points", kMaxPoints));
        }
        std::vector<std::size_t> idx(groups.size(), 0);
        const std::size_t nseeds = std::max<std::size_t>(1, st.seeds.size());
        for (std::size_t p = 0; p < count; ++p) {
            // the last group varies fastest; seeds innermost
            std::size_t rest = p / nseeds;
            for (std::size_t g = groups.size(); g-- > 0;) {
                const std::size_t n = groups[g].front()->values.size();
                idx[g] = rest % n;
                rest /= n;
            }
            SweepPoint pt;
            pt.study = st.name;
            toml::table cfg = base;
            std::vector<std::string> parts;
            std::set<std::string> given;
            auto apply = [&](const std::string& key, const toml::node& v, const std::string& by) {
                for (const auto& grp : alternatives) {
                    if (std::find(grp.begin(), grp.end(), key) == grp.end()) continue;
                    for (const auto& other : grp) {
                        if (other == key) continue;
                        if (const auto* old = get_dotted(cfg, other)) {
                            pt.replaced[other] = {{"value", to_json(*old)}, {"replaced_by", key}};
                            erase_dotted(cfg, other);
                        }
                    }
                }
                set_dotted(cfg, key, v, by, fail);
                pt.settings[key] = to_json(v);
                given.insert(key);
            };
            for (auto&& [k, v] : spec.set)
                apply(std::string(k.str()), v, "[sweep] set");
            for (auto&& [k, v] : st.set)
                apply(std::string(k.str()), v, fmt::format("study '{}' set", st.name));
            for (auto&& [k, v] : spec.overrides)
                apply(std::string(k.str()), v, "--set");
            for (std::size_t g = 0; g < groups.size(); ++g)
                for (const auto* ax : groups[g]) {
                    const auto& v = ax->values[idx[g]];
                    apply(ax->key, v, fmt::format("study '{}', axis '{}'", st.name, ax->key));
                    pt.parameters[ax->name] = to_json(v);
                    pt.axis_keys[ax->name] = ax->key;
                    parts.push_back(ax->name + "=" + value_label(v));
                }
            if (!st.seeds.empty()) {
                const auto seed = st.seeds[p % nseeds];
                apply(spec.seed_key, toml::value<std::int64_t>(seed), "seeds");
                pt.parameters["seed"] = seed;
                pt.axis_keys["seed"] = spec.seed_key;
                parts.push_back("seed=" + std::to_string(seed));
            }
            for (auto&& [k, v] : defaults) {
                const std::string key(k.str());
                if (given.count(key)) continue;
                set_dotted(cfg, key, v, "defaults", fail);
                pt.settings[key] = to_json(v);
            }
            std::string name;
            for (const auto& s : parts)
                name += (name.empty() ? "" : ",") + s;
            if (name.empty()) name = "base";
            if (name.size() > 160)
                name = name.substr(0, 150) + ",h" + core::hash_hex(name).substr(0, 8);
            pt.name = name;
            pt.stage = st.name + "/" + name;
            if (!stages.insert(pt.stage).second)
                fail(fmt::format("study '{}'", st.name),
                     fmt::format("two points are named '{}' (values that print alike)", pt.stage));
            std::ostringstream ss;
            ss << cfg;
            pt.config_text = ss.str() + "\n";
            plan.points.push_back(std::move(pt));
        }
    }
    std::string h = spec.command + "\n";
    for (const auto& a : spec.args)
        h += a + "\x1f";
    h += "\n";
    for (const auto& pt : plan.points)
        h += pt.stage + "\n" + pt.config_text + "\n";
    for (const auto& th : spec.then) {
        h += "then " + th.name + " " + th.command + " " + th.output + "\n";
        for (const auto& a : th.args)
            h += a + "\x1f";
        h += "\n";
    }
    plan.hash = core::hash_hex(h);
    return plan;
}

json SweepPlan::to_json() const {
    json j;
    j["format"] = 1;
    j["name"] = spec.name;
    j["description"] = spec.description;
    j["command"] = spec.command;
    j["args"] = spec.args;
    j["spec"] = spec.file.string();
    j["spec_hash"] = core::hash_hex(spec.text);
    j["base"] = spec.base.string();
    j["seed_key"] = spec.seed_key;
    j["plan_hash"] = hash;
    j["overrides"] = spec.override_args;
    j["collect"] = spec.collect;
    j["slurm"] = spec.slurm;
    j["then"] = json::array();
    for (const auto& th : spec.then)
        j["then"].push_back({{"name", th.name},
                             {"command", th.command},
                             {"args", th.args},
                             {"takes_point", th.takes_point},
                             {"output", th.output}});
    j["studies"] = json::array();
    for (const auto& st : spec.studies) {
        json s;
        s["name"] = st.name;
        s["description"] = st.description;
        s["seeds"] = st.seeds;
        s["axes"] = json::array();
        for (const auto& ax : st.axes) {
            json a = {{"key", ax.key}, {"name", ax.name}, {"zip", ax.zip}};
            a["values"] = gs::runner::to_json(ax.values);
            s["axes"].push_back(a);
        }
        json set = json::object();
        for (auto&& [k, v] : st.set)
            set[std::string(k.str())] = gs::runner::to_json(v);
        s["set"] = set;
        j["studies"].push_back(s);
    }
    j["points"] = json::array();
    for (const auto& pt : points) {
        j["points"].push_back({{"stage", pt.stage},
                               {"study", pt.study},
                               {"name", pt.name},
                               {"dir", "runs/" + pt.stage},
                               {"config", "points/" + pt.stage + ".toml"},
                               {"parameters", pt.parameters},
                               {"axis_keys", pt.axis_keys},
                               {"settings", pt.settings},
                               {"replaced", pt.replaced}});
    }
    return j;
}

} // namespace gs::runner
