#include "stepping/scheme.hpp"

#include "stepping/constant_scheme.hpp"
#include "stepping/global_scheme.hpp"
#include "stepping/individual_binned_scheme.hpp"
#include "stepping/individual_scheme.hpp"

namespace itsph {

std::unique_ptr<SteppingScheme> make_scheme(const SimParams& p, const std::vector<Vec3>& x, const std::vector<Vec3>& v) {
    switch (p.scheme) {
        case Scheme::Constant: return std::make_unique<ConstantScheme>();
        case Scheme::Global: return std::make_unique<GlobalScheme>();
        case Scheme::Individual: return std::make_unique<IndividualScheme>(p, x, v);
        case Scheme::IndividualBinned: return std::make_unique<IndividualBinnedScheme>(p, x, v);
    }
    throw std::invalid_argument("scheme " + scheme_name(p.scheme) + " has no implementation");
}

}  // namespace itsph
