// itsph — the settings table: every component's rows of SimParams (core/params.hpp), put
// together in one order, and the one validate() that checks them.
//
// Each component declares the rows of its own fields next to its code (name, member, unit,
// rule, doc) and the rules between them; this file only concatenates the rows, in the order
// of the fields in SimParams, and adds the one row that ties the components together
// (gravity, which the fluid and the bodies share). The bindings, itsph.PARAMETERS, the
// command line, docs/settings.md (scripts/param_table.py) and the stubs derive from the table.
#pragma once

#include <vector>

#include "core/params.hpp"

namespace itsph {

/// Every SimParams field once, in declaration order, with its unit, rule and doc.
///
/// A table of records with pointers to members, rather than an X-macro that would
/// declare the struct too: SimParams stays a plain struct that the engine, the
/// debugger and an editor read as it is, its initialisers stay the defaults, and the
/// table is ordinary data that validate(), the bindings and Python iterate at run time.
/// C++17 cannot list a struct's fields, so nothing here catches a field missing from
/// the table; tests/test_params.py compares the table with the fields of SimParams.
/// The defaults of lambda_v, lambda_f and lambda_c depend on the scheme
/// (apply_scheme_defaults); the table's default column is the global scheme's.
const std::vector<ParamInfo>& parameter_table();

/// Throws std::invalid_argument naming the first field (in table order) out of its
/// rule, its value and the rule: "dt_max must be finite and > 0 [s], got -1"; then the
/// rules between fields (pressure_solver = dfsph: summation density, no
/// extrapolated walls; each minimum iteration count at most its maximum).
void validate(const SimParams& p);

}  // namespace itsph
