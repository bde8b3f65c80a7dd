// itsph — the one wrapper over OpenMP.
//
// Every per-particle loop of the engine goes through parallel_for with a static
// schedule. Each iteration writes only its own outputs (gather, never scatter),
// so results do not depend on the number of threads.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

namespace itsph {

inline int thread_count() {
#ifdef _OPENMP
    return omp_get_max_threads();
#else
    return 1;
#endif
}

inline int thread_index() {
#ifdef _OPENMP
    return omp_get_thread_num();
#else
    return 0;
#endif
}

/// f(i) for i in [0, n), in parallel; iterations must be independent.
template <class F>
void parallel_for(std::size_t n, F&& f) {
    const std::ptrdiff_t count = static_cast<std::ptrdiff_t>(n);
#pragma omp parallel for schedule(static)
    for (std::ptrdiff_t i = 0; i < count; ++i) f(static_cast<std::size_t>(i));
}

/// f(begin, end, chunk) on `chunks` contiguous chunks of [0, n), one per thread.
/// Chunk c covers [n*c/chunks, n*(c+1)/chunks): the split depends only on `chunks`.
template <class F>
void parallel_chunks(std::size_t n, int chunks, F&& f) {
#pragma omp parallel for schedule(static, 1) num_threads(chunks)
    for (int c = 0; c < chunks; ++c) {
        const std::size_t b = n * static_cast<std::size_t>(c) / static_cast<std::size_t>(chunks);
        const std::size_t e = n * static_cast<std::size_t>(c + 1) / static_cast<std::size_t>(chunks);
        f(b, e, c);
    }
}

/// f(begin, end, chunk) on `chunks` contiguous chunks of [0, n), handed out to
/// the threads dynamically (load balance). Chunk c covers [n*c/chunks,
/// n*(c+1)/chunks), whichever thread runs it: f must write only chunk c's outputs.
template <class F>
void parallel_chunks_dynamic(std::size_t n, int chunks, F&& f) {
#pragma omp parallel for schedule(dynamic, 1)
    for (int c = 0; c < chunks; ++c) {
        const std::size_t b = n * static_cast<std::size_t>(c) / static_cast<std::size_t>(chunks);
        const std::size_t e = n * static_cast<std::size_t>(c + 1) / static_cast<std::size_t>(chunks);
        f(b, e, c);
    }
}

/// f(i) for i in [0, n), in parallel with dynamic blocks of `block` iterations;
/// iterations must be independent (the result is then the same for any schedule).
template <class F>
void parallel_for_dynamic(std::size_t n, std::size_t block, F&& f) {
    const std::ptrdiff_t blocks = static_cast<std::ptrdiff_t>((n + block - 1) / block);
#pragma omp parallel for schedule(dynamic, 1)
    for (std::ptrdiff_t c = 0; c < blocks; ++c) {
        const std::size_t b = static_cast<std::size_t>(c) * block;
        const std::size_t e = std::min(n, b + block);
        for (std::size_t i = b; i < e; ++i) f(i);
    }
}

/// Σ of f(i) over i in [0, n), in blocks of a fixed size summed in parallel, the blocks then
/// added in order: the same bits for any thread count.
template <class F>
double ordered_sum(std::size_t n, F&& f) {
    constexpr std::size_t kBlock = 1024;
    const std::size_t blocks = (n + kBlock - 1) / kBlock;
    std::vector<double> partial(blocks, 0);
    parallel_for(blocks, [&](std::size_t b) {
        double s = 0;
        for (std::size_t i = b * kBlock, e = std::min(n, i + kBlock); i < e; ++i) s += f(i);
        partial[b] = s;
    });
    double total = 0;
    for (double s : partial) total += s;
    return total;
}

}  // namespace itsph
