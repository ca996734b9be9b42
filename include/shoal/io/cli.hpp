#pragma once
/// \file
/// \brief Command-line options for the drivers: declared with a name, a help text, a default and
/// a valid range; parsing errors name the option, the value and what is valid.

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/core/memory.hpp"

namespace shoal {

/// \brief A minimal `--name value` parser (plus `--flag`s and `--help`).
class CommandLine {
public:
    explicit CommandLine(std::string program, std::string description)
        : program_(std::move(program)), description_(std::move(description)) {}

    /// \brief A real-valued option with default and closed valid range [lo, hi].
    CommandLine& number(std::string name, double& target, std::string help, double lo, double hi) {
        add(name, help + " (default " + brief(target) + ", range [" + brief(lo) + ", " + brief(hi) + "])",
            [name, &target, lo, hi](std::string_view text) {
                target = parse_number(name, text);
                if (!(target >= lo && target <= hi))
                    throw invalid_argument("option --" + name + ": " + std::string(text) + " is outside the valid range [" +
                                           brief(lo) + ", " + brief(hi) + "]");
            });
        return *this;
    }
    /// \brief An optional real-valued option (absent: std::nullopt), range [lo, hi].
    CommandLine& optional_number(std::string name, std::optional<double>& target, std::string help, double lo, double hi) {
        add(name, help + " (range [" + brief(lo) + ", " + brief(hi) + "])",
            [name, &target, lo, hi](std::string_view text) {
                const double v = parse_number(name, text);
                if (!(v >= lo && v <= hi))
                    throw invalid_argument("option --" + name + ": " + std::string(text) + " is outside the valid range [" +
                                           brief(lo) + ", " + brief(hi) + "]");
                target = v;
            });
        return *this;
    }
    /// \brief An integer option in [lo, hi].
    CommandLine& integer(std::string name, int& target, std::string help, int lo, int hi) {
        add(name, help + " (default " + std::to_string(target) + ", range [" + std::to_string(lo) + ", " + std::to_string(hi) + "])",
            [name, &target, lo, hi](std::string_view text) {
                const double v = parse_number(name, text);
                // The range first: casting a double outside int's range is undefined behaviour.
                if (!(v >= lo && v <= hi) || v != std::trunc(v))
                    throw invalid_argument("option --" + name + ": " + std::string(text) + " is not an integer in [" +
                                           std::to_string(lo) + ", " + std::to_string(hi) + "]");
                target = static_cast<int>(v);
            });
        return *this;
    }
    /// \brief A choice among fixed words.
    CommandLine& choice(std::string name, std::string& target, std::string help, std::vector<std::string> allowed) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : "|") + a;
        add(name, help + " (" + list + ", default " + target + ")", [name, &target, allowed, list](std::string_view text) {
            for (const auto& a : allowed)
                if (a == text) {
                    target = a;
                    return;
                }
            throw invalid_argument("option --" + name + ": '" + std::string(text) + "' is not one of " + list);
        });
        return *this;
    }
    /// \brief A free-text option (a path).
    CommandLine& text(std::string name, std::string& target, std::string help) {
        add(name, help + " (default " + target + ")", [name, &target](std::string_view t) {
            if (t.empty()) throw invalid_argument("option --" + name + ": the value is empty");
            target = std::string(t);
        });
        return *this;
    }
    /// \brief A switch without value.
    CommandLine& flag(std::string name, bool& target, std::string help) {
        flags_[name] = &target;
        help_.push_back("  --" + name + "\n      " + help);
        return *this;
    }

    /// \brief Parses argv. Returns false when --help was asked (the usage is then printed).
    /// Throws `invalid_argument` naming the option on any error.
    bool parse(int argc, const char* const* argv) {
        for (int a = 1; a < argc; ++a) {
            const std::string_view arg = argv[a];
            if (arg == "--help" || arg == "-h") {
                std::fputs(usage().c_str(), stdout);
                return false;
            }
            if (arg.substr(0, 2) != "--") throw invalid_argument("unexpected argument '" + std::string(arg) + "' (see --help)");
            const std::string name(arg.substr(2));
            if (auto f = flags_.find(name); f != flags_.end()) {
                *f->second = true;
                continue;
            }
            const auto o = options_.find(name);
            if (o == options_.end()) throw invalid_argument("unknown option --" + name + " (see --help)");
            if (a + 1 >= argc) throw invalid_argument("option --" + name + " needs a value");
            o->second(argv[++a]);
        }
        return true;
    }

    [[nodiscard]] std::string usage() const {
        std::string u = "usage: " + program_ + " [options]\n" + description_ + "\n\noptions:\n";
        for (const auto& h : help_) u += h + "\n";
        return u + "  --help\n      print this help\n";
    }

private:
    static std::string brief(double v) {
        char text[32];
        std::snprintf(text, sizeof text, "%g", v);
        return text;
    }
    void add(const std::string& name, const std::string& help, std::function<void(std::string_view)> set) {
        options_[name] = std::move(set);
        help_.push_back("  --" + name + " VALUE\n      " + help);
    }
    static double parse_number(const std::string& name, std::string_view text) {
        const std::string s(text);
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(s.c_str(), &end);
        if (s.empty() || end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v))
            throw invalid_argument("option --" + name + ": '" + s + "' is not a finite number");
        return v;
    }

    std::string program_, description_;
    std::map<std::string, std::function<void(std::string_view)>> options_;
    std::map<std::string, bool*> flags_;
    std::vector<std::string> help_;
};

/// \brief Parses a comma-separated list of numbers given to option `--option`, each in [lo, hi]
/// (or (lo, hi) when `open`); `what` says what a value is, for the message, e.g. "position, m
/// from the wave-maker". Throws `invalid_argument` naming the option and the bad item.
inline std::vector<double> parse_number_list(std::string_view option, const std::string& text, double lo, double hi, bool open,
                                             std::string_view what) {
    std::vector<double> values;
    std::stringstream in(text + (text.empty() || text.back() != ',' ? "" : ","));  // "2," has an empty last item
    std::string item;
    while (std::getline(in, item, ',')) {
        char* end = nullptr;
        errno = 0;
        const double v = std::strtod(item.c_str(), &end);
        const bool inside = open ? (v > lo && v < hi) : (v >= lo && v <= hi);
        if (item.empty() || *end != '\0' || errno == ERANGE || !inside)
            throw invalid_argument("option --" + std::string(option) + ": '" + item + "' is not a " + std::string(what) + " in " +
                                   (open ? "(" : "[") + detail::to_text(lo) + ", " + detail::to_text(hi) + (open ? ")" : "]"));
        values.push_back(v);
    }
    return values;
}

/// \brief Runs a driver body and maps shoal's exceptions to the drivers' exit codes: 2 for bad
/// input (`invalid_argument`, the run never started), 128 + the signal number for a run stopped
/// by SIGINT or SIGTERM (`interrupted`, 130 or 143, as shells report it), 3 for a numerical
/// failure or any other error; the message goes to stderr prefixed with the program name.
/// It first calls `retain_freed_memory()` (core/memory.hpp): a driver runs one long simulation.
template <class Body>
int driver_main(const char* program, Body&& body) {
    retain_freed_memory();
    try {
        return body();
    } catch (const invalid_argument& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return 2;
    } catch (const interrupted& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return 128 + e.signal_number();
    } catch (const std::exception& e) {
        std::fprintf(stderr, "%s: %s\n", program, e.what());
        return 3;
    }
}

}  // namespace shoal
