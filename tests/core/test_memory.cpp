// retain_freed_memory (core/memory.hpp): after it, a large block freed and allocated again is
// served from memory the process already has, without page faults (Linux with glibc; elsewhere,
// and under AddressSanitizer, the call reports that it has no effect).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdio>
#include <cstring>
#include <memory>

#include "shoal/core/memory.hpp"

// AddressSanitizer replaces the allocator, and its mallopt changes nothing (it returns 0).
#if defined(__SANITIZE_ADDRESS__)
#define SHOAL_TEST_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SHOAL_TEST_ASAN 1
#endif
#endif

#if defined(__GLIBC__) && defined(__linux__)
#include <sys/resource.h>
#endif

namespace test_memory {

#if defined(SHOAL_TEST_ASAN)
TEST_CASE("retain_freed_memory: reports that it has no effect under AddressSanitizer's allocator", "[core][memory]") {
    CHECK_FALSE(shoal::retain_freed_memory());
}
#elif defined(__GLIBC__) && defined(__linux__)
namespace {
long minor_faults() {
    rusage usage{};
    getrusage(RUSAGE_SELF, &usage);
    return usage.ru_minflt;
}

// Page faults taken while a fresh block of `bytes` is allocated and written once.
long faults_to_fill(std::size_t bytes) {
    const long before = minor_faults();
    auto block = std::make_unique<unsigned char[]>(bytes);  // value-initialised: every page written
    volatile unsigned char sink = block[bytes / 2];
    (void)sink;
    return minor_faults() - before;
}
}  // namespace

TEST_CASE("retain_freed_memory: a freed 64 MiB block is reused without page faults", "[core][memory]") {
    REQUIRE(shoal::retain_freed_memory());
    constexpr std::size_t bytes = std::size_t(64) << 20;  // 16,384 pages of 4 KiB
    // The first fill faults its pages in unless an earlier test left that much free heap (the
    // test runner sets retain_freed_memory too); the second is served from the kept heap. With
    // glibc's defaults a block this large is mapped and unmapped each time: 16,384 faults both times.
    const long first = faults_to_fill(bytes);
    const long second = faults_to_fill(bytes);
    std::printf("retain_freed_memory: 64 MiB block filled twice: %ld then %ld minor page faults (pages: %zu)\n", first, second,
                bytes / 4096);
    CHECK(second < 100);  // a few for the allocator's own bookkeeping, not one per page
}
#else
TEST_CASE("retain_freed_memory: reports that it has no effect without glibc", "[core][memory]") {
    CHECK_FALSE(shoal::retain_freed_memory());
}
#endif

}  // namespace test_memory
