#include "fluid_state.hpp"

#include "parallel.hpp"

namespace itsph {

void FluidState::resize(std::size_t n) {
    x.resize(n, Vec3::Zero());
    v.resize(n, Vec3::Zero());
    a.resize(n, Vec3::Zero());
    rho.resize(n, 0);
    p.resize(n, 0);
    id.resize(n, 0);
}

namespace {

template <class T>
void permute_array(std::vector<T>& data, const std::vector<Index>& order, std::vector<T>& scratch) {
    scratch.resize(data.size());
    parallel_for(data.size(), [&](std::size_t s) { scratch[s] = data[order[s]]; });
    // Copy back rather than swap: the arrays keep their addresses, so NumPy views stay valid.
    parallel_for(data.size(), [&](std::size_t s) { data[s] = scratch[s]; });
}

}  // namespace

void FluidState::permute(const std::vector<Index>& order) {
    std::vector<Vec3> vec_scratch;
    std::vector<Real> real_scratch;
    std::vector<Index> index_scratch;
    permute_array(x, order, vec_scratch);
    permute_array(v, order, vec_scratch);
    permute_array(a, order, vec_scratch);
    permute_array(rho, order, real_scratch);
    permute_array(p, order, real_scratch);
    permute_array(id, order, index_scratch);
}

}  // namespace itsph
