// The drivers' command-line parser (shoal/io/cli.hpp): every bad value is refused with
// shoal::invalid_argument naming the option; the regressions the option fuzzer
// (tests/fuzz/fuzz_driver_options.cpp) has inputs for are checked here too.
#include <catch2/catch.hpp>

#include <optional>
#include <string>
#include <vector>

#include "shoal/io/cli.hpp"

using Catch::Matchers::Contains;

namespace {

struct Parsed {
    double dx = 0.04;
    std::optional<double> dt;
    int threads = 0;
    std::string solver = "wcsph", out = "out";
    bool quick = false;
};

bool parse(Parsed& p, std::vector<const char*> args) {
    shoal::CommandLine cli("driver", "a test driver");
    cli.number("dx", p.dx, "spacing", 1e-4, 1.0)
        .optional_number("dt", p.dt, "fixed step", 1e-9, 1.0)
        .integer("threads", p.threads, "threads", 0, 1024)
        .choice("solver", p.solver, "scheme", {"wcsph", "isph"})
        .text("out", p.out, "folder")
        .flag("quick", p.quick, "short run");
    args.insert(args.begin(), "driver");
    return cli.parse(static_cast<int>(args.size()), args.data());
}

}  // namespace

TEST_CASE("command-line options are read, with their defaults kept when absent", "[io][cli]") {
    Parsed p;
    REQUIRE(parse(p, {"--dx", "0.02", "--threads", "2", "--solver", "isph", "--quick"}));
    CHECK(p.dx == 0.02);
    CHECK(p.threads == 2);
    CHECK(p.solver == "isph");
    CHECK(p.quick);
    CHECK_FALSE(p.dt.has_value());
    CHECK(p.out == "out");
}

TEST_CASE("bad command-line values are refused naming the option", "[io][cli]") {
    const std::vector<std::pair<std::vector<const char*>, const char*>> bad = {
        {{"--dx", "0"}, "--dx"},          {{"--dx", "abc"}, "--dx"},        {{"--dx", "nan"}, "--dx"},
        {{"--dx", "1e999"}, "--dx"},      {{"--dx", ""}, "--dx"},           {{"--dx"}, "--dx"},
        {{"--dt", "-1"}, "--dt"},         {{"--threads", "1.5"}, "--threads"}, {{"--threads", "-1"}, "--threads"},
        // Found by reading, caught by UBSan: a value past long long's range was cast before
        // the range check (undefined behaviour). Also in tests/fuzz/regressions.
        {{"--threads", "1e300"}, "--threads"}, {{"--threads", "-1e300"}, "--threads"},
        {{"--solver", "sph"}, "--solver"}, {{"--out", ""}, "--out"},        {{"--nope", "1"}, "--nope"},
        {{"stray"}, "stray"},
    };
    for (const auto& [args, option] : bad) {
        Parsed p;
        INFO("arguments starting " << args.front());
        CHECK_THROWS_AS(parse(p, args), shoal::invalid_argument);
        CHECK_THROWS_WITH(parse(p, args), Contains(option));
    }
}

TEST_CASE("comma-separated number lists are read and bad items refused by name", "[io][cli]") {
    CHECK(shoal::parse_number_list("gauges", "1,2.5,6", 0, 18, true, "gauge position") == std::vector<double>{1, 2.5, 6});
    CHECK(shoal::parse_number_list("probe-heights", "0,3", 0, 3, false, "height").size() == 2);
    for (const char* text : {"1,,2", "1,x", "0", "18", "1e999", "-1", "2,"}) {
        INFO(text);
        CHECK_THROWS_WITH(shoal::parse_number_list("gauges", text, 0, 18, true, "gauge position"),
                          Contains("--gauges") && Contains("(0, 18)"));
    }
    CHECK_THROWS_WITH(shoal::parse_number_list("probe-heights", "3.5", 0, 3, false, "height"), Contains("[0, 3]"));
}
