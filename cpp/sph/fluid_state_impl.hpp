// itsph — template definitions of fluid_state.hpp.
#pragma once

#include "core/parallel.hpp"

namespace itsph {

template <class T>
void permute_array(std::vector<T>& data, const std::vector<Index>& order) {
    if (data.empty()) return;
    std::vector<T> scratch(order.size());
    parallel_for(order.size(), [&](std::size_t s) { scratch[s] = data[order[s]]; });
    // Copy back rather than swap: the arrays keep their addresses, so NumPy views stay valid
    // (a shorter order shrinks the array, which keeps its capacity).
    data.resize(order.size());
    parallel_for(order.size(), [&](std::size_t s) { data[s] = scratch[s]; });
}

}  // namespace itsph
