#pragma once
/// \file
/// \brief A small CSV time-series writer (header first; one row per call; flushed per row so a
/// crashed run keeps what it wrote).

#include <filesystem>
#include <fstream>
#include <string>

#include "shoal/core/errors.hpp"

namespace shoal {

class CsvWriter {
public:
    CsvWriter(const std::filesystem::path& path, const std::string& header) : out_(path, std::ios::trunc) {
        if (!out_) throw io_error("shoal: cannot open '" + path.string() + "' for writing");
        out_.precision(10);
        out_ << header << '\n';
        out_.flush();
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
    std::ofstream out_;
};

}  // namespace shoal
