// itsph — values as text for error messages: every message about bad input names
// the field, the value it got and the rule (DESIGN.md: clear errors).
#pragma once

#include <sstream>
#include <string>

#include "core/types.hpp"

namespace itsph {

/// A number with 9 significant digits (enough to tell values apart in a message).
inline std::string to_text(Real v) {
    std::ostringstream o;
    o.precision(9);
    o << v;
    return o.str();
}

inline std::string to_text(const Vec3& v) {
    return "(" + to_text(v[0]) + ", " + to_text(v[1]) + ", " + to_text(v[2]) + ")";
}

/// "[lo, hi]" of a box.
inline std::string to_text(const Box& b) { return "[" + to_text(b.lo) + ", " + to_text(b.hi) + "]"; }

}  // namespace itsph
