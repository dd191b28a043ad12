#pragma once
// Binary serialisation for checkpoints: plain little-endian copies of trivially copyable
// values and vectors of them, with bounds checks on reading (a truncated or corrupted
// checkpoint throws std::invalid_argument, never reads past the end).
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace gs::core {

class ByteWriter {
  public:
    template <class T>
    void pod(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        const auto* b = reinterpret_cast<const std::uint8_t*>(&v);
        out.insert(out.end(), b, b + sizeof(T));
    }
    template <class T>
    void vec(const std::vector<T>& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        pod(static_cast<std::uint64_t>(v.size()));
        const auto* b = reinterpret_cast<const std::uint8_t*>(v.data());
        out.insert(out.end(), b, b + v.size() * sizeof(T));
    }
    void str(const std::string& s) { vec(std::vector<char>(s.begin(), s.end())); }
    std::vector<std::uint8_t> out;
};

class ByteReader {
  public:
    ByteReader(const std::uint8_t* p, std::size_t n) : p_(p), n_(n) {}
    template <class T>
    void pod(T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        if (sizeof(T) > n_ - at_) throw std::invalid_argument("checkpoint: truncated");
        std::memcpy(&v, p_ + at_, sizeof(T));
        at_ += sizeof(T);
    }
    template <class T>
    void vec(std::vector<T>& v, std::uint64_t expect = UINT64_MAX) {
        static_assert(std::is_trivially_copyable_v<T>);
        std::uint64_t n;
        pod(n);
        if (expect != UINT64_MAX && n != expect)
            throw std::invalid_argument("checkpoint: array of " + std::to_string(n) +
                                        " entries, expected " + std::to_string(expect));
        if (n > (n_ - at_) / sizeof(T))
            throw std::invalid_argument("checkpoint: truncated (array runs past the end)");
        v.resize(n);
        if (n) std::memcpy(v.data(), p_ + at_, n * sizeof(T));
        at_ += n * sizeof(T);
    }
    void str(std::string& s) {
        std::vector<char> c;
        vec(c);
        s.assign(c.begin(), c.end());
    }
    bool done() const { return at_ == n_; }

  private:
    const std::uint8_t* p_;
    std::size_t n_, at_ = 0;
};

// FNV-1a 64 over bytes (checkpoint checksums).
inline std::uint64_t fnv1a_bytes(const std::uint8_t* p, std::size_t n) {
    std::uint64_t h = 1469598103934665603ull;
    for (std::size_t i = 0; i < n; ++i) {
        h ^= p[i];
        h *= 1099511628211ull;
    }
    return h;
}

// A framed blob: 8-byte magic, u32 version, u64 payload size, u64 checksum, payload.
std::vector<std::uint8_t> frame_blob(const char (&magic)[8], std::uint32_t version,
                                     const std::vector<std::uint8_t>& payload);
// Returns the payload; throws std::invalid_argument for a wrong magic, version, size or
// checksum.
std::vector<std::uint8_t> unframe_blob(const char (&magic)[8], std::uint32_t version,
                                       const std::vector<std::uint8_t>& blob, const char* what);

} // namespace gs::core
