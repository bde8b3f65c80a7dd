#include "sph/fluid_state.hpp"

#include "core/parallel.hpp"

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

void FluidState::enable_individual(bool binned) {
    const std::size_t n = size();
    x_last = x;
    v_last = v;
    a_last.assign(n, Vec3::Zero());
    rho_last.assign(n, 0);
    drho_last.assign(n, 0);
    t_last.assign(n, 0);
    condition_dt.assign(n, 0);
    individual_dt.assign(n, 0);
    active.assign(n, 1);
    if (binned) {
        bin.assign(n, 0);
        due_tick.assign(n, 0);
    }
}

void FluidState::permute(const std::vector<Index>& order) {
    std::vector<Vec3> vec_scratch;
    std::vector<Real> real_scratch;
    std::vector<Index> index_scratch;
    std::vector<std::uint8_t> flag_scratch;
    for (std::vector<Vec3>* arr : {&x, &v, &a, &x_last, &v_last, &a_last})
        if (!arr->empty()) permute_array(*arr, order, vec_scratch);
    for (std::vector<Real>* arr : {&rho, &p, &rho_last, &drho_last, &t_last, &condition_dt, &individual_dt})
        if (!arr->empty()) permute_array(*arr, order, real_scratch);
    permute_array(id, order, index_scratch);
    if (!active.empty()) permute_array(active, order, flag_scratch);
    if (!bin.empty()) permute_array(bin, order, flag_scratch);
    if (!due_tick.empty()) {
        std::vector<std::uint64_t> tick_scratch;
        permute_array(due_tick, order, tick_scratch);
    }
}

}  // namespace itsph
