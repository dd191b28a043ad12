#pragma once
// TOML configuration with typed access, dotted keys ("contact.k_n"), command-line
// overrides ("--set contact.mu=0") and detection of unknown keys: every key that is read
// is marked, and check_all_used() rejects any key nobody asked for (a typo).
#include "core/error.hpp"

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace gs::core {

class Config {
  public:
    Config() = default;
    // Throws InputError naming the file when it cannot be read or parsed.
    static Config load(const std::string& path);
    static Config parse(std::string_view text, std::string source_name);

    // "a.b=value": value is a TOML value (number, boolean, string, array); a bare word that
    // is not valid TOML is taken as a string.  Throws InputError on a malformed assignment.
    void set_override(std::string_view assignment);

    bool has(std::string_view key) const;

    double get_double(std::string_view key, double fallback);
    double require_double(std::string_view key);
    std::optional<double> find_double(std::string_view key);
    std::int64_t get_int(std::string_view key, std::int64_t fallback);
    bool get_bool(std::string_view key, bool fallback);
    std::string get_string(std::string_view key, std::string fallback);
    std::vector<double> get_double_array(std::string_view key, std::vector<double> fallback);

    // Throws InputError listing the first key that was never read (unknown key).
    void check_all_used() const;
    // The same, restricted to keys under the given top-level sections (a command reads only
    // its own sections of a shared file such as configs/paper.toml).
    void check_all_used_in(const std::vector<std::string>& sections) const;

    // Canonical TOML text of the configuration (after overrides): used for hashes and to
    // record the configuration next to the outputs.
    std::string canonical_text() const;
    const std::string& source() const { return source_; }

    // Every key any Config of this process has been asked for (found or not), sorted: what a
    // command reads (`granshear sweep` checks that each swept key is one of them).
    static std::vector<std::string> keys_read_in_process();

    // Error helper: "<source>: key '<key>': <reason>".
    [[noreturn]] void fail(std::string_view key, std::string_view reason) const;

  private:
    const toml::node* lookup(std::string_view key) const;
    void mark(std::string_view key);
    toml::table table_;
    std::string source_ = "<config>";
    std::set<std::string, std::less<>> used_;
};

// Range checks that name the key.
void require_positive(Config& c, std::string_view key, double value);
void require_nonnegative(Config& c, std::string_view key, double value);
void require_range(Config& c, std::string_view key, double value, double lo, double hi);

// FNV-1a 64-bit hash as 16 hex digits (stable across runs and machines).
std::string hash_hex(std::string_view text);

} // namespace gs::core
