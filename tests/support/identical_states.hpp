#pragma once
// Test helper: whether two solver states hold the same particle data, byte for byte (through
// their checkpoints), and the same time and step. Used by the restart tests.

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "shoal/io/checkpoint.hpp"

namespace shoal_test {

/// Writes both states as checkpoints into `dir` (created if missing), as TAG_a.ckp and
/// TAG_b.ckp, and compares the bytes. Each caller gives its own tag: ctest runs test cases as
/// concurrent processes, and two of them writing the same file make one fail ("cannot rename").
template <class State>
bool identical_states(const State& a, const State& b, const std::filesystem::path& dir, const std::string& tag) {
    if (a.particles.size() != b.particles.size() || a.time != b.time || a.step != b.step) return false;
    std::filesystem::create_directories(dir);
    const auto fa = dir / (tag + "_a.ckp"), fb = dir / (tag + "_b.ckp");
    shoal::write_checkpoint(fa, a, "x");
    shoal::write_checkpoint(fb, b, "x");
    std::ifstream ia(fa, std::ios::binary), ib(fb, std::ios::binary);
    const std::vector<char> ba((std::istreambuf_iterator<char>(ia)), {}), bb((std::istreambuf_iterator<char>(ib)), {});
    return ba == bb;
}

}  // namespace shoal_test
