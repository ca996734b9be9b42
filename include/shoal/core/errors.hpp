#pragma once
/// \file
/// \brief The exception hierarchy of shoal and helpers that validate user input.
///
/// Every message names the parameter (or particle index), the offending value and the
/// valid range, so that a typo in a scene file is found at once.

#include <charconv>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>

namespace shoal {

/// \brief Base of every exception shoal throws.
class error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// \brief A user-supplied parameter or input is outside its valid range.
class invalid_argument : public error {
public:
    using error::error;
};

/// \brief A particle lies outside the declared (closed or periodic) bounds of the domain.
class out_of_domain : public invalid_argument {
public:
    using invalid_argument::invalid_argument;
};

/// \brief The numerical solution failed (NaN, divergence, solver breakdown).
class numerical_failure : public error {
public:
    using error::error;
};

/// \brief A run stopped by SIGINT or SIGTERM (after writing its final checkpoint, if it keeps one).
class interrupted : public error {
public:
    interrupted(const std::string& what, int signal_number) : error(what), signal_(signal_number) {}
    [[nodiscard]] int signal_number() const { return signal_; }

private:
    int signal_;
};

/// \brief Reading or writing a file failed.
class io_error : public error {
public:
    using error::error;
};

namespace detail {

/// Text of a value for a message: floating-point values in their shortest form that reads back
/// to the same value (0.1, not 0.10000000000000001), everything else through operator<<.
template <class T>
std::string to_text(const T& value) {
    if constexpr (std::is_floating_point_v<T>) {
        char text[64];
        const auto [end, status] = std::to_chars(text, text + sizeof text, value);
        if (status == std::errc{}) return std::string(text, end);
    }
    std::ostringstream os;
    os.precision(17);
    os << value;
    return os.str();
}

}  // namespace detail

/// \brief Throws `invalid_argument` saying that `name` = `value` is outside `valid_range`.
template <class T>
[[noreturn]] void throw_invalid(std::string_view name, const T& value, std::string_view valid_range) {
    throw invalid_argument("shoal: parameter '" + std::string(name) + "' = " + detail::to_text(value) +
                           " is invalid; valid range: " + std::string(valid_range));
}

/// \brief Requires a finite value strictly greater than zero.
template <class T>
void require_positive(std::string_view name, T value) {
    if (!(std::isfinite(value) && value > T(0))) throw_invalid(name, value, "finite and > 0");
}

/// \brief Requires a finite value greater than or equal to zero.
template <class T>
void require_non_negative(std::string_view name, T value) {
    if (!(std::isfinite(value) && value >= T(0))) throw_invalid(name, value, "finite and >= 0");
}

/// \brief Requires a finite value.
template <class T>
void require_finite(std::string_view name, T value) {
    if (!std::isfinite(value)) throw_invalid(name, value, "finite");
}

/// \brief Requires `lo <= value <= hi` (closed interval, finite).
template <class T>
void require_in_range(std::string_view name, T value, T lo, T hi) {
    if (!(value >= lo && value <= hi))
        throw_invalid(name, value, "[" + detail::to_text(lo) + ", " + detail::to_text(hi) + "]");
}

}  // namespace shoal
