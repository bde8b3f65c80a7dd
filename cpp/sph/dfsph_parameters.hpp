// itsph — the pressure solver's settings: pressure_solver and DFSPH's (sph/dfsph.hpp), their
// rows of parameter_table() (world/settings.hpp) and the rules between them and the others.
#pragma once

#include <vector>

#include "core/params.hpp"

namespace itsph {

/// pressure_solver and the DFSPH solves' stopping rules, in table order.
std::vector<ParamInfo> dfsph_parameters();
/// The rules between fields under pressure_solver = dfsph: summation density, no extrapolated
/// walls, each minimum iteration count at most its maximum (std::invalid_argument naming the
/// field, the value and the rule; nothing under wcsph).
void check_dfsph_parameters(const SimParams& p);

}  // namespace itsph
