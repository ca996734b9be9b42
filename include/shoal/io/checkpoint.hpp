#pragma once
/// \file
/// \brief Checkpoints: the whole simulation state (every particle field, time, step) in a
/// versioned binary file, written atomically, read back bit for bit, and refused with a clear
/// error when truncated, corrupted or written by another build of the solver.
///
/// Format, version 1 (host byte order, recorded by an endianness tag):
///
///     "SHOALCKP"                      8 bytes
///     u32 format version (1), u32 endianness tag 0x01020304
///     u32 dimension, u32 scalar bytes (4 float, 8 double)
///     u32 n, n bytes: policy signature (the solver type, see checkpoint_signature)
///     u64 particle count, f64 time, u64 step
///     u32 field count; per field: u32 n, n bytes name, u32 bytes per value, count x value bytes
///     u64 FNV-1a checksum of every byte before it
///
/// The solvers keep no state between steps beyond the particle fields, time and step (ISPH
/// warm-starts its pressure solve from the pressure field), so a run restarted from a checkpoint
/// continues bit-identically.

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <typeinfo>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/core/fields.hpp"
#include "shoal/core/vec.hpp"
#include "shoal/io/atomic_file.hpp"

namespace shoal {

/// \brief A checkpoint that cannot be used: unreadable, truncated, corrupted, another format
/// version, or written by a different solver composition, dimension or scalar type.
class checkpoint_error : public io_error {
public:
    using io_error::io_error;
};

inline constexpr std::uint32_t checkpoint_format_version = 1;

/// \brief The solver composition a checkpoint belongs to: its name and full type (every policy).
template <class Solver>
std::string checkpoint_signature() {
    return std::string(Solver::name) + ":" + typeid(Solver).name();
}

namespace detail {

inline constexpr char checkpoint_magic[8] = {'S', 'H', 'O', 'A', 'L', 'C', 'K', 'P'};
inline constexpr std::uint32_t endianness_tag = 0x01020304;

/// FNV-1a, 64 bit.
inline std::uint64_t fnv1a(std::span<const char> bytes) {
    std::uint64_t h = 1469598103934665603ULL;
    for (std::size_t k = 0; k < bytes.size(); ++k) {
        h ^= static_cast<unsigned char>(bytes[k]);
        h *= 1099511628211ULL;
    }
    return h;
}

class ByteWriter {
public:
    template <class T>
    void put(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        put_bytes(&value, sizeof(T));
    }
    // Grown, then copied into: GCC 12 reported a range insert here as overflowing its
    // destination (-Wstringop-overflow, a false positive that came and went with inlining
    // decisions elsewhere in the translation unit).
    void put_bytes(const void* data, std::size_t n) {
        if (n == 0) return;
        const std::size_t at = bytes_.size();
        bytes_.resize(at + n);
        std::memcpy(bytes_.data() + at, data, n);
    }
    void put_text(std::string_view s) {
        put(static_cast<std::uint32_t>(s.size()));
        put_bytes(s.data(), s.size());
    }
    std::vector<char>& bytes() { return bytes_; }

private:
    std::vector<char> bytes_;
};

class ByteReader {
public:
    ByteReader(std::span<const char> bytes, std::size_t end, std::string file) : bytes_(bytes), end_(end), file_(std::move(file)) {}
    template <class T>
    T get(const char* what) {
        T value;
        get_bytes(&value, sizeof(T), what);
        return value;
    }
    void get_bytes(void* out, std::size_t n, const char* what) {
        if (n > end_ - pos_) fail(std::string("truncated while reading ") + what);
        if (n == 0) return;  // an empty field's data() may be null, which memcpy must not get
        std::memcpy(out, bytes_.data() + pos_, n);
        pos_ += n;
    }
    std::string get_text(const char* what) {
        const auto n = get<std::uint32_t>(what);
        if (n > end_ - pos_) fail(std::string("truncated while reading ") + what);
        std::string s(bytes_.data() + pos_, n);
        pos_ += n;
        return s;
    }
    [[nodiscard]] bool at_end() const { return pos_ == end_; }
    [[noreturn]] void fail(const std::string& why) const { throw checkpoint_error("shoal: checkpoint '" + file_ + "': " + why); }

private:
    std::span<const char> bytes_;
    std::size_t end_, pos_ = 0;
    std::string file_;
};

// A field's values are stored as their raw bytes: scalars, enums and fixed-size Eigen vectors
// and matrices (contiguous scalars, no padding).
template <class T>
constexpr bool raw_storable() {
    if constexpr (std::is_base_of_v<Eigen::MatrixBase<T>, T>)
        return sizeof(T) == static_cast<std::size_t>(T::SizeAtCompileTime) * sizeof(typename T::Scalar);
    else
        return std::is_trivially_copyable_v<T>;
}

template <class P, class F>
void write_field(ByteWriter& w, const P& particles) {
    using T = typename P::template value_t<F>;
    static_assert(raw_storable<T>(), "shoal: a checkpointed field must be stored as plain bytes");
    w.put_text(F::name);
    w.put(static_cast<std::uint32_t>(sizeof(T)));
    const auto values = particles[F{}];
    w.put_bytes(values.data(), values.size() * sizeof(T));
}

template <class P, class F>
void read_field(ByteReader& r, P& particles) {
    using T = typename P::template value_t<F>;
    const std::string name = r.get_text("a field name");
    if (name != F::name) r.fail("expected field '" + std::string(F::name) + "', found '" + name + "' (another field layout)");
    const auto bytes = r.get<std::uint32_t>("a field's value size");
    if (bytes != sizeof(T))
        r.fail("field '" + name + "' has " + std::to_string(bytes) + "-byte values, this build expects " + std::to_string(sizeof(T)));
    auto values = particles[F{}];
    r.get_bytes(values.data(), values.size() * sizeof(T), ("field '" + name + "'").c_str());
}

/// Bytes one particle takes in a checkpoint (its values, without the field headers).
template <class P, class... Fields>
constexpr std::size_t bytes_per_particle(FieldList<Fields...>) {
    return (sizeof(typename P::template value_t<Fields>) + ... + 0);
}

template <class P, class... Fields>
void write_fields(ByteWriter& w, const P& particles, FieldList<Fields...>) {
    w.put(static_cast<std::uint32_t>(sizeof...(Fields)));
    (write_field<P, Fields>(w, particles), ...);
}
template <class P, class... Fields>
void read_fields(ByteReader& r, P& particles, FieldList<Fields...>) {
    const auto count = r.get<std::uint32_t>("the field count");
    if (count != sizeof...(Fields))
        r.fail("it holds " + std::to_string(count) + " fields, this solver carries " + std::to_string(sizeof...(Fields)));
    (read_field<P, Fields>(r, particles), ...);
}

}  // namespace detail

/// \brief Writes `state` (particles, time, step) to `path` atomically (temporary file, flush,
/// rename): a crash while writing leaves the previous checkpoint intact.
template <class State>
void write_checkpoint(const std::filesystem::path& path, const State& state, std::string_view signature) {
    using P = decltype(state.particles);
    detail::ByteWriter w;
    w.put_bytes(detail::checkpoint_magic, sizeof detail::checkpoint_magic);
    w.put(checkpoint_format_version);
    w.put(detail::endianness_tag);
    w.put(static_cast<std::uint32_t>(P::dim));
    w.put(static_cast<std::uint32_t>(sizeof(typename P::scalar_type)));
    w.put_text(signature);
    w.put(static_cast<std::uint64_t>(state.particles.size()));
    w.put(static_cast<double>(state.time));
    w.put(static_cast<std::uint64_t>(state.step));
    detail::write_fields(w, state.particles, typename P::fields{});
    const std::uint64_t sum = detail::fnv1a(w.bytes());
    w.put(sum);
    write_file_atomically(path, [&](std::ostream& out) { out.write(w.bytes().data(), static_cast<std::streamsize>(w.bytes().size())); });
}

/// \brief Replaces `state` by the checkpoint held in `bytes` (`origin` names it in messages),
/// after checking its checksum, format version, byte order, dimension, scalar type, policy
/// signature, layout and time. Throws checkpoint_error (and leaves `state` untouched) when any of
/// them does not match. Any byte string is safe to pass (the fuzz target tests/fuzz feeds it).
template <class State>
void read_checkpoint(std::span<const char> bytes, const std::string& origin, State& state, std::string_view signature) {
    using P = decltype(state.particles);
    constexpr std::size_t sum_bytes = sizeof(std::uint64_t);
    if (bytes.size() < sizeof detail::checkpoint_magic + sum_bytes ||
        std::memcmp(bytes.data(), detail::checkpoint_magic, sizeof detail::checkpoint_magic) != 0)
        throw checkpoint_error("shoal: checkpoint '" + origin + "': not a shoal checkpoint (no SHOALCKP header)");
    detail::ByteReader r(bytes, bytes.size() - sum_bytes, origin);
    char magic[8];
    r.get_bytes(magic, sizeof magic, "the header");
    const auto version = r.get<std::uint32_t>("the format version");
    if (version != checkpoint_format_version)
        r.fail("format version " + std::to_string(version) + ", this build reads version " + std::to_string(checkpoint_format_version));
    if (r.get<std::uint32_t>("the byte order") != detail::endianness_tag) r.fail("written with another byte order");
    std::uint64_t stored_sum;
    std::memcpy(&stored_sum, bytes.data() + bytes.size() - sum_bytes, sum_bytes);
    if (detail::fnv1a(bytes.first(bytes.size() - sum_bytes)) != stored_sum) r.fail("checksum mismatch (truncated or corrupted)");
    const auto dim = r.get<std::uint32_t>("the dimension");
    if (dim != static_cast<std::uint32_t>(P::dim))
        r.fail("dimension " + std::to_string(dim) + ", this solver is " + std::to_string(P::dim) + "D");
    const auto scalar = r.get<std::uint32_t>("the scalar type");
    if (scalar != sizeof(typename P::scalar_type))
        r.fail(std::string("scalar type ") + (scalar == 4 ? "float" : scalar == 8 ? "double" : std::to_string(scalar) + "-byte") +
               ", this solver uses " + (sizeof(typename P::scalar_type) == 4 ? "float" : "double"));
    const std::string stored_signature = r.get_text("the policy signature");
    if (stored_signature != signature)
        r.fail("written by another solver composition ('" + stored_signature + "'), this run is '" + std::string(signature) + "'");
    const auto count = r.get<std::uint64_t>("the particle count");
    constexpr std::size_t per_particle = detail::bytes_per_particle<P>(typename P::fields{});
    if (count > bytes.size() / per_particle)  // checked before anything is allocated
        r.fail("particle count " + std::to_string(count) + " does not fit in " + std::to_string(bytes.size()) + " bytes");
    const auto time = r.get<double>("the time");
    if (!std::isfinite(time)) r.fail("the time is " + detail::to_text(time) + ", not a finite number");
    const auto step = r.get<std::uint64_t>("the step");
    P particles(static_cast<std::size_t>(count));
    detail::read_fields(r, particles, typename P::fields{});
    if (!r.at_end()) r.fail("unexpected bytes after the last field");
    state.particles = std::move(particles);
    state.time = time;
    state.step = static_cast<std::size_t>(step);
}

/// \brief Replaces `state` by the checkpoint in the file `path` (see the overload above).
template <class State>
void read_checkpoint(const std::filesystem::path& path, State& state, std::string_view signature) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw checkpoint_error("shoal: cannot open checkpoint '" + path.string() + "'");
    const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    read_checkpoint(std::span<const char>(bytes), path.string(), state, signature);
}

/// \brief For drivers: reads the checkpoint a `--restart FILE` option names into `state` and
/// returns its time; an unusable file is bad input (invalid_argument naming the option), so the
/// driver exits with code 2 before writing anything.
template <class State>
double restart_from(const std::filesystem::path& path, State& state, std::string_view signature,
                    std::string_view option = "--restart") {
    try {
        read_checkpoint(path, state, signature);
    } catch (const checkpoint_error& e) {
        throw invalid_argument("option " + std::string(option) + ": " + e.what());
    }
    return state.time;
}

}  // namespace shoal
