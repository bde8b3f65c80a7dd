#include "world/settings.hpp"

#include <sstream>

#include "core/kernel.hpp"
#include "neighbors/neighbor_search.hpp"
#include "sph/boundary.hpp"
#include "sph/density_model.hpp"
#include "sph/dfsph_parameters.hpp"
#include "sph/viscosity.hpp"
#include "sph/wcsph.hpp"
#include "stepping/stepping_parameters.hpp"
#include "world/outflow.hpp"

namespace itsph {

namespace {

/// The rows that tie the components together.
std::vector<ParamInfo> world_parameters() {
    using P = SimParams;
    using R = ParamRule;
    return {
        {"gravity", &P::gravity, "m/s^2", R::finite_only(), "gravity g (y up)"},
    };
}

[[noreturn]] void reject(const ParamInfo& info, const char* suffix, const std::string& value) {
    std::ostringstream msg;
    msg << info.name << suffix << " must be " << info.rule.text(info.unit) << ", got " << value;
    throw std::invalid_argument(msg.str());
}

std::string shown(Real v) {
    std::ostringstream t;
    t.precision(17);
    t << v;
    return t.str();
}

}  // namespace

const std::vector<ParamInfo>& parameter_table() {
    static const std::vector<ParamInfo> table = [] {
        std::vector<ParamInfo> t;
        for (const std::vector<ParamInfo>& rows :
             {fluid_parameters(), viscosity_parameters(), boundary_parameters(), world_parameters(),
              time_step_parameters(), neighbor_parameters(), activity_parameters(), density_model_parameters(),
              kernel_parameters(), outflow_parameters(), dfsph_parameters()})
            t.insert(t.end(), rows.begin(), rows.end());
        return t;
    }();
    return table;
}

void validate(const SimParams& p) {
    for (const ParamInfo& info : parameter_table()) {
        std::visit(Overloaded{[&](Real SimParams::*m) {
                                  if (!info.rule.admits(p.*m)) reject(info, "", shown(p.*m));
                              },
                              [&](int SimParams::*m) {
                                  if (!info.rule.admits(p.*m)) reject(info, "", std::to_string(p.*m));
                              },
                              [&](Vec3 SimParams::*m) {
                                  const char* suffix[] = {"[0]", "[1]", "[2]"};
                                  for (int a = 0; a < 3; ++a)
                                      if (!info.rule.admits((p.*m)[a])) reject(info, suffix[a], shown((p.*m)[a]));
                              },
                              [](bool SimParams::*) {}, [](auto) {}},
                   info.member);
    }
    // The rules between fields, each component's.
    check_dfsph_parameters(p);
}

}  // namespace itsph
