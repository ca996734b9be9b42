#pragma once
/// \file
/// \brief Row-major sparse matrices put together from rows built chunk by chunk (the PPE's
/// assembly, `assemble_csr`, and the multigrid set-up's products, `detail::build_rows`).

#include <Eigen/SparseCore>
#include <algorithm>
#include <cstddef>
#include <utility>
#include <vector>

#include "shoal/core/parallel.hpp"

namespace shoal::detail {

/// Z (rows x cols) from the first `chunk_count` chunks of entries: chunk c holds, as (column,
/// value), the entries of rows c x rows_per_chunk onwards, row after row; count[i + 1] holds the
/// number of entries of row i (count[0] = 0), and is turned into Z's row starts. Each chunk is
/// copied to its place (chunks side by side on the threads): Z does not depend on them.
template <class S>
void gather_chunks(Eigen::Index rows, Eigen::Index cols, std::size_t rows_per_chunk, const std::vector<std::vector<std::pair<int, S>>>& chunks,
                   std::size_t chunk_count, std::vector<int>& count, Eigen::SparseMatrix<S, Eigen::RowMajor, int>& Z) {
    for (std::size_t i = 0; i < static_cast<std::size_t>(rows); ++i) count[i + 1] += count[i];
    Z.resize(rows, cols);
    Z.resizeNonZeros(count[static_cast<std::size_t>(rows)]);
    std::copy(count.begin(), count.begin() + rows + 1, Z.outerIndexPtr());
    int* inner = Z.innerIndexPtr();
    S* value = Z.valuePtr();
    const auto last = static_cast<std::ptrdiff_t>(chunk_count);
    SHOAL_OMP(parallel for schedule(static))
    for (std::ptrdiff_t c = 0; c < last; ++c) {
        auto at = static_cast<std::size_t>(count[static_cast<std::size_t>(c) * rows_per_chunk]);
        for (const auto& [col, v] : chunks[static_cast<std::size_t>(c)]) {
            inner[at] = col;
            value[at] = v;
            ++at;
        }
    }
}

}  // namespace shoal::detail
