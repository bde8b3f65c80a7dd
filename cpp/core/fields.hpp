// itsph — named per-particle arrays: the one list of fields each state declares.
//
// A state struct (FluidState, IndividualState, BinState) lists its arrays once, in a
// static for_each_field(self, f) calling f(FieldInfo, array). Reordering iterates that
// list; so do the frames written for ParaView (the fields with an output name, through
// World::frame_fields) and checkpoints, through the helpers below: save_fields copies the
// arrays into a FieldSet, check_fields validates a FieldSet against the state (presence,
// type, rows, finiteness) without changing anything, restore_fields copies them back.
#pragma once

#include <algorithm>
#include <string>
#include <variant>

#include "core/types.hpp"

namespace itsph {

/// What a state says of one of its arrays.
struct FieldInfo {
    const char* name;    ///< the checkpoint's key, and the name in the engine
    const char* output;  ///< the point-data name in the fluid frames (VTU), or nullptr when not written
};

/// One named array of a checkpoint.
using FieldData = std::variant<std::vector<Real>, std::vector<Vec3>, std::vector<Index>, std::vector<std::uint8_t>,
                               std::vector<std::uint64_t>>;
struct NamedField {
    std::string name;
    FieldData data;
    bool scalar = false;  ///< a single value (a 0-d array in the checkpoint file)
};
using FieldSet = std::vector<NamedField>;

[[noreturn]] inline void bad_field(const std::string& field, const std::string& rule) {
    throw std::invalid_argument("checkpoint field '" + field + "' " + rule);
}

/// The array `name` of type T in `in`; std::invalid_argument when missing or of another type.
template <class T>
const std::vector<T>& field_of(const FieldSet& in, const std::string& name) {
    for (const NamedField& f : in)
        if (f.name == name) {
            if (const auto* a = std::get_if<std::vector<T>>(&f.data)) return *a;
            bad_field(name, "has the wrong element type");
        }
    bad_field(name, "is missing");
}

template <class T>
void check_rows(const std::vector<T>& a, std::size_t n, const std::string& field) {
    if (a.size() != n) bad_field(field, "must have " + std::to_string(n) + " rows for this scene, got " + std::to_string(a.size()));
}

inline void check_finite(const std::vector<Vec3>& a, const std::string& field) {
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!a[i].allFinite()) bad_field(field, "must be finite, row " + std::to_string(i) + " is not");
}
inline void check_finite(const std::vector<Real>& a, const std::string& field) {
    for (std::size_t i = 0; i < a.size(); ++i)
        if (!std::isfinite(a[i])) bad_field(field, "must be finite, row " + std::to_string(i) + " is not");
}
template <class T>
void check_finite(const std::vector<T>&, const std::string&) {}  // integers are always finite

/// Append a copy of every field of `state` to `out`.
template <class State>
void save_fields(const State& state, FieldSet& out) {
    State::for_each_field(state, [&](const FieldInfo& info, const auto& array) { out.push_back(NamedField{info.name, array}); });
}

/// Every field of `state` is in `in`, with its type, `rows` rows and finite values.
template <class State>
void check_fields(const State& state, const FieldSet& in, std::size_t rows) {
    State::for_each_field(state, [&](const FieldInfo& info, const auto& array) {
        using T = typename std::decay_t<decltype(array)>::value_type;
        const std::vector<T>& a = field_of<T>(in, info.name);
        check_rows(a, rows, info.name);
        check_finite(a, info.name);
    });
}

/// Copy the fields of `in` (checked) into `state`, element-wise: the arrays keep their
/// addresses (NumPy views stay valid) when their size does not change.
template <class State>
void restore_fields(State& state, const FieldSet& in) {
    State::for_each_field(state, [&](const FieldInfo& info, auto& array) {
        using T = typename std::decay_t<decltype(array)>::value_type;
        const std::vector<T>& a = field_of<T>(in, info.name);
        array.resize(a.size());
        std::copy(a.begin(), a.end(), array.begin());
    });
}

}  // namespace itsph
