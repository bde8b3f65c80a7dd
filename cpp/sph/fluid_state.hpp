// itsph — the mutable state of the fluid particles, one contiguous array per field.
//
// The fields are listed once, in for_each_field: reordering, checkpoints (save,
// validate, restore) and the bindings iterate that list. A stepping scheme keeps
// its own per-particle state (stepping/individual_state.hpp) with a list of its own.
#pragma once

#include "core/fields.hpp"

namespace itsph {

struct FluidState {
    std::vector<Vec3> x;    ///< position [m], (N,)
    std::vector<Vec3> v;    ///< velocity [m/s], (N,)
    std::vector<Vec3> a;    ///< acceleration of the last force evaluation [m/s^2], (N,)
    std::vector<Real> rho;  ///< density [kg/m^3], (N,)
    std::vector<Real> p;    ///< pressure [Pa], (N,)
    std::vector<Index> id;  ///< stable particle id, unchanged by reordering, (N,)

    /// f(FieldInfo, array) for every per-particle field, in a fixed order (the checkpoint's
    /// names, and the point-data names of the fluid frames; x is the frames' points).
    template <class Self, class F>
    static void for_each_field(Self& s, F&& f) {
        f(FieldInfo{"x", nullptr}, s.x), f(FieldInfo{"v", "velocity"}, s.v), f(FieldInfo{"a", nullptr}, s.a);
        f(FieldInfo{"rho", "density"}, s.rho), f(FieldInfo{"p", "pressure"}, s.p), f(FieldInfo{"id", "id"}, s.id);
    }

    std::size_t size() const { return x.size(); }
    bool empty() const { return x.empty(); }
    void resize(std::size_t n);
    /// Reorder every array: new slot s holds the particle that was at order[s] (a shorter
    /// order keeps only the particles it names).
    void permute(const std::vector<Index>& order);
};

/// Reorder one per-particle array in place (its address kept, so NumPy views stay valid):
/// new slot s holds the element that was at order[s]; an order shorter than the array drops
/// the elements it does not name (the array shrinks to order.size()). Empty arrays are left alone.
template <class T>
void permute_array(std::vector<T>& data, const std::vector<Index>& order);

}  // namespace itsph

#include "sph/fluid_state_impl.hpp"
