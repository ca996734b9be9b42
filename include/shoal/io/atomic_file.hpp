#pragma once
/// \file
/// \brief Writing a file atomically: to a temporary name, flushed, then renamed over the target,
/// so a reader (or a crash) never sees a half-written file.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <system_error>

#include "shoal/core/errors.hpp"

namespace shoal {

/// \brief Calls `write(std::ostream&)` into `path`.tmp, then renames it to `path`.
template <class WriteFn>
void write_file_atomically(const std::filesystem::path& path, WriteFn&& write) {
    const std::filesystem::path tmp = path.string() + ".tmp";
    {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw io_error("shoal: cannot open '" + tmp.string() + "' for writing");
        write(out);
        out.flush();
        if (!out) throw io_error("shoal: writing '" + tmp.string() + "' failed");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, path, ec);
    if (ec) throw io_error("shoal: cannot rename '" + tmp.string() + "' to '" + path.string() + "': " + ec.message());
}

}  // namespace shoal
