#pragma once
/// \file
/// \brief Optional OpenMP: pragmas that vanish (without warnings) when OpenMP is off.

#include "shoal/core/errors.hpp"

#if defined(_OPENMP)
#include <omp.h>
#endif

#define SHOAL_DETAIL_PRAGMA(x) _Pragma(#x)
#if defined(_OPENMP)
/// \brief `SHOAL_OMP(parallel for)` expands to `#pragma omp parallel for` when OpenMP is on.
#define SHOAL_OMP(...) SHOAL_DETAIL_PRAGMA(omp __VA_ARGS__)
#else
#define SHOAL_OMP(...)
#endif

namespace shoal {

/// \brief Whether shoal was compiled with OpenMP.
inline constexpr bool has_openmp =
#if defined(_OPENMP)
    true;
#else
    false;
#endif

/// \brief Number of threads a parallel region will use (1 without OpenMP).
inline int max_threads() {
#if defined(_OPENMP)
    return omp_get_max_threads();
#else
    return 1;
#endif
}

/// \brief The calling thread's number in its parallel region (0 outside one, and without OpenMP).
inline int thread_index() {
#if defined(_OPENMP)
    return omp_get_thread_num();
#else
    return 0;
#endif
}

/// \brief The number of threads in the calling thread's parallel region (1 outside one, and without OpenMP).
inline int thread_count() {
#if defined(_OPENMP)
    return omp_get_num_threads();
#else
    return 1;
#endif
}

/// \brief Sets the number of threads for later parallel regions (no effect without OpenMP).
inline void set_threads(int threads) {
    if (threads < 1) throw_invalid("threads", threads, "integer >= 1");
#if defined(_OPENMP)
    omp_set_num_threads(threads);
#endif
}

}  // namespace shoal
