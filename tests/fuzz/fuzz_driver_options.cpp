// libFuzzer target: the drivers' command-line parsing and option checks (examples/
// beach_driver.hpp for open_beach and seawall, examples/dam_break_options.hpp), on arbitrary
// argument lists. The input is split at newlines: the first line names the driver (open_beach,
// seawall, anything else dam_break), each further line is one argument. Bad options must be
// refused with shoal::invalid_argument; any other exception, a crash or a sanitizer report is a
// bug. Nothing is simulated and nothing is written.
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "beach_driver.hpp"
#include "dam_break_options.hpp"

namespace {

std::vector<std::string> split_lines(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> lines(1);
    for (std::size_t k = 0; k < size && lines.size() <= 64; ++k) {
        if (data[k] == '\n')
            lines.emplace_back();
        else
            lines.back() += static_cast<char>(data[k]);
    }
    return lines;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    std::freopen("/dev/null", "w", stdout);  // --help prints the usage there
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::string> lines = split_lines(data, size);
    std::vector<const char*> argv;
    for (const auto& line : lines) argv.push_back(line.c_str());  // argv[0] is the driver's name
    const int argc = static_cast<int>(argv.size());
    try {
        if (lines[0] == "open_beach" || lines[0] == "seawall") {
            beach::Options opt = lines[0] == "seawall" ? beach::seawall_defaults() : beach::open_beach_defaults();
            if (beach::parse(argc, argv.data(), "fuzz", "fuzz", opt)) beach::check_options(opt);
        } else {
            dam_break::Options opt;
            if (dam_break::parse(argc, argv.data(), opt)) dam_break::check_options(opt);
        }
    } catch (const shoal::invalid_argument&) {
    }
    return 0;
}
