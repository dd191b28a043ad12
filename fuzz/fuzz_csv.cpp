// libFuzzer target: the CSV reader answers any input with a table or gs::InputError.
#include "core/io.hpp"

#include <cstddef>
#include <cstdint>
#include <string_view>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string_view text(reinterpret_cast<const char*>(data), size);
    try {
        auto t = gs::core::parse_csv(text, "fuzz.csv", 4096);
        if (t.rows() == 0) __builtin_trap(); // parse_csv promises at least one row
        for (const auto& c : t.data)
            if (c.size() != t.rows()) __builtin_trap(); // and a rectangular table
    } catch (const gs::InputError&) {
    }
    return 0;
}
