// itsph — the stepping schemes' settings: their rows of parameter_table() (world/settings.hpp).
//
// The defaults of lambda_v, lambda_f and lambda_c depend on the scheme
// (apply_scheme_defaults, core/params.hpp); the table's default column is the global scheme's.
#pragma once

#include <vector>

#include "core/params.hpp"

namespace itsph {

/// The scheme and its Δt rules (Eqs. 15–20 and the limiter between neighbours' steps), in table order.
std::vector<ParamInfo> time_step_parameters();
/// The individual schemes' activity (which particles a step updates).
std::vector<ParamInfo> activity_parameters();

}  // namespace itsph
