#pragma once
/// \file
/// \brief A small CSV time-series writer (header first; one row per call; flushed per row so a
/// crashed run keeps what it wrote), which can resume a file after a restart.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "shoal/core/errors.hpp"
#include "shoal/io/atomic_file.hpp"

namespace shoal {

class CsvWriter {
public:
    CsvWriter(const std::filesystem::path& path, const std::string& header) : out_(path, std::ios::trunc) {
        if (!out_) throw io_error("shoal: cannot open '" + path.string() + "' for writing");
        out_.precision(10);
        out_ << header << '\n';
        out_.flush();
    }
    /// \brief Continues `path` after a restart at time `t_restart`: keeps its header (which must be
    /// `header`) and the rows whose first column (the time) is <= t_restart, drops later ones (the
    /// interrupted run went on past its checkpoint), then appends. A missing file starts afresh.
    static CsvWriter resume(const std::filesystem::path& path, const std::string& header, double t_restart) {
        std::ifstream in(path);
        if (!in) return CsvWriter(path, header);
        std::string line;
        std::getline(in, line);
        if (line != header)
            throw io_error("shoal: cannot resume '" + path.string() + "': its header is '" + line + "', expected '" + header + "'");
        std::vector<std::string> kept{line};
        while (std::getline(in, line)) {
            const double t = std::strtod(line.c_str(), nullptr);
            if (t <= t_restart + 1e-9 * (1 + std::abs(t_restart))) kept.push_back(line);
        }
        in.close();
        write_file_atomically(path, [&](std::ostream& os) {
            for (const auto& l : kept) os << l << '\n';
        });
        return CsvWriter(path);
    }

    /// \brief A fresh file, or with `t_restart` the resumed one (see resume).
    static CsvWriter open(const std::filesystem::path& path, const std::string& header, std::optional<double> t_restart) {
        return t_restart ? resume(path, header, *t_restart) : CsvWriter(path, header);
    }

    template <class... Values>
    void row(const Values&... values) {
        int k = 0;
        (..., (out_ << (k++ ? "," : "") << values));
        out_ << '\n';
        out_.flush();
        if (!out_) throw io_error("shoal: writing a CSV row failed");
    }

private:
    explicit CsvWriter(const std::filesystem::path& path) : out_(path, std::ios::app) {
        if (!out_) throw io_error("shoal: cannot open '" + path.string() + "' for appending");
        out_.precision(10);
    }
    std::ofstream out_;
};

/// \brief The rows of a numeric CSV file written by CsvWriter (its header first, which must be
/// `header`): each row's values as numbers. Throws io_error where the file cannot be read, its
/// header differs or a row holds other than `header`'s count of numbers.
inline std::vector<std::vector<double>> read_csv_numbers(const std::filesystem::path& path, const std::string& header) {
    std::ifstream in(path);
    if (!in) throw io_error("shoal: cannot read '" + path.string() + "'");
    std::string line;
    std::getline(in, line);
    if (line != header) throw io_error("shoal: '" + path.string() + "' has the header '" + line + "', expected '" + header + "'");
    std::size_t columns = 1;
    for (char c : header) columns += c == ',';
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
        std::vector<double> row;
        const char* at = line.c_str();
        for (;;) {
            char* end = nullptr;
            const double v = std::strtod(at, &end);
            if (end == at) break;
            row.push_back(v);
            at = end;
            if (*at != ',') break;
            ++at;
        }
        if (row.size() != columns || *at != '\0')
            throw io_error("shoal: '" + path.string() + "' row " + std::to_string(rows.size() + 1) + " is not " + std::to_string(columns) +
                           " numbers: '" + line + "'");
        rows.push_back(std::move(row));
    }
    return rows;
}

}  // namespace shoal
