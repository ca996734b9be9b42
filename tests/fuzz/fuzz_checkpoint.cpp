// libFuzzer target: the checkpoint reader (shoal/io/checkpoint.hpp) on arbitrary bytes.
// A well-formed input is read; anything else must be refused with shoal::checkpoint_error.
// Any other exception, a crash or a sanitizer report is a bug. Each input is tried twice: as
// given, and with its last 8 bytes replaced by the right checksum, so that mutations reach the
// parser behind the checksum instead of stopping at it.
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include <shoal/integrators/wcsph.hpp>
#include <shoal/io/checkpoint.hpp>

#include "fuzz_solver.hpp"

namespace {

void read_or_refuse(const std::vector<char>& bytes) {
    typename fuzz::Solver::state_type state;
    try {
        shoal::read_checkpoint(std::span<const char>(bytes), "fuzz input", state, shoal::checkpoint_signature<fuzz::Solver>());
    } catch (const shoal::checkpoint_error&) {
        return;
    }
    // Accepted: every field has one value per particle (the reader sized them together).
    const auto& p = state.particles;
    if (p[shoal::field::position].size() != p.size() || p[shoal::field::velocity].size() != p.size() ||
        p[shoal::field::density].size() != p.size())
        std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<char> bytes(data, data + size);
    read_or_refuse(bytes);
    if (bytes.size() > sizeof(std::uint64_t)) {
        const std::size_t body = bytes.size() - sizeof(std::uint64_t);
        const std::uint64_t sum = shoal::detail::fnv1a(std::span<const char>(bytes).first(body));
        std::memcpy(bytes.data() + body, &sum, sizeof sum);
        read_or_refuse(bytes);
    }
    return 0;
}
