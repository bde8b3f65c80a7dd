// The time-step rules of cpp/stepping/time_stepping.hpp that are pure functions:
// condition_dt (Eq. 15 and the square root of Eq. 20), capped_condition_dt (dt_max and the
// acoustic cap λ_c h/c), system_dt of the constant and global schemes, and bin_ticks.
// Expected values are worked out by hand for r = 0.01 m (h = 4r = 0.04 m).
#include <limits>

#include "check.hpp"
#include "stepping/global_scheme.hpp"
#include "stepping/time_stepping.hpp"

using namespace itsph;

namespace {

const Real kInf = std::numeric_limits<Real>::infinity();

SimParams params() {
    SimParams p;
    p.particle_radius = 0.01;  // h = 0.04 m
    p.lambda_v = 0.4;
    p.lambda_f = 0.25;
    p.lambda_c = 0.2;
    p.speed_of_sound = 20;
    p.dt_max = 5e-3;
    p.dt_fixed = 1e-4;
    return p;
}

/// Eq. 15 alone, Eq. 20's force term alone, and the smaller of both: λ_v h/v = 0.4·0.04/v,
/// λ_f √(h/a) = 0.25 √(0.04/a). Catches λ_v and λ_f swapped, the square root missing
/// (λ_f h/a), h taken as r or as the spacing 2r, and max for min.
void condition_dt_terms() {
    const SimParams p = params();
    CHECK_REL(condition_dt(p, 2.0, 0.0), 0.008, 1e-15);      // λ_v h/v; a = 0 gives no bound
    CHECK_REL(condition_dt(p, 0.0, 16.0), 0.0125, 1e-15);    // λ_f √(h/a) = 0.25 · 0.05
    CHECK_REL(condition_dt(p, 2.0, 16.0), 0.008, 1e-15);     // the velocity term is the smaller
    CHECK_REL(condition_dt(p, 0.5, 16.0), 0.0125, 1e-15);    // the force term is the smaller (0.032 vs 0.0125)
    CHECK_REL(condition_dt(p, 1.0, 0.0025), 0.016, 1e-15);   // 0.25 √16 = 1 > 0.016
}

/// A particle at rest (v = 0, a = 0) has no condition step: +∞, not 0 or NaN, and the
/// term that is unbounded is skipped while the other still binds. Catches a step initialised
/// to 0 or to dt_max (that is capped_condition_dt's job) and a zero speed or acceleration
/// turned into a zero step (λ_v v/h, say) instead of no bound.
void condition_dt_unbounded_terms_skipped() {
    const SimParams p = params();
    CHECK_EQ(condition_dt(p, 0.0, 0.0), kInf);
    CHECK_REL(condition_dt(p, 0.0, 0.04), 0.25, 1e-15);  // only the force term: 0.25 √(0.04/0.04)
    CHECK_REL(condition_dt(p, 0.04, 0.0), 0.4, 1e-15);  // only the velocity term: 0.4·0.04/0.04
}

/// capped_condition_dt = min(condition_dt, dt_max, λ_c h/c), with λ_c h/c = 0.2·0.04/20 =
/// 4e-4 s. Catches the acoustic cap missing, applied when λ_c = 0 (which would give a zero
/// step), dt_max missing (a particle at rest would get an infinite step), and c², √c or
/// the spacing in place of c and h.
void capped_condition_dt_caps() {
    SimParams p = params();
    CHECK_REL(capped_condition_dt(p, 0.0, 0.0), 4e-4, 1e-15);    // at rest: the acoustic cap
    CHECK_REL(capped_condition_dt(p, 100.0, 0.0), 1.6e-4, 1e-15);  // λ_v h/v = 1.6e-4 below the cap
    p.lambda_c = 0;  // the acoustic cap off
    CHECK_REL(capped_condition_dt(p, 0.0, 0.0), 5e-3, 1e-15);    // at rest: dt_max
    CHECK_REL(capped_condition_dt(p, 2.0, 0.0), 5e-3, 1e-15);    // 0.008 > dt_max
    CHECK_REL(capped_condition_dt(p, 10.0, 0.0), 1.6e-3, 1e-15);  // below dt_max: the condition itself
    p.dt_max = 1e-3;
    CHECK_REL(capped_condition_dt(p, 0.0, 16.0), 1e-3, 1e-15);
    p.lambda_c = 0.5;
    p.speed_of_sound = 10;  // λ_c h/c = 2e-3 > dt_max: dt_max binds
    CHECK_REL(capped_condition_dt(p, 0.0, 0.0), 1e-3, 1e-15);
}

/// system_dt: the constant scheme returns dt_fixed whatever the state (even a state whose
/// condition step is far smaller); the global scheme is Eq. 19, capped_condition_dt of the
/// extrema, bit for bit. Catches a constant scheme that adapts, a global scheme that skips
/// the caps, and v_max and a_max swapped.
void system_dt_schemes() {
    SimParams p = params();
    StateExtrema e;
    e.v_max = 50;
    e.a_max = 1e6;
    p.scheme = Scheme::Constant;
    CHECK_EQ(system_dt(p, e), 1e-4);
    p.dt_fixed = 3e-3;
    CHECK_EQ(system_dt(p, e), 3e-3);  // even above the adaptive step (λ_f √(h/a) = 5e-5)
    p.scheme = Scheme::Global;
    CHECK_EQ(system_dt(p, e), capped_condition_dt(p, e.v_max, e.a_max));
    CHECK_REL(system_dt(p, e), 5e-5, 1e-15);  // 0.25 √(0.04/1e6)
    e.v_max = 0.1;  // 0.4·0.04/0.1 = 0.16
    e.a_max = 1e-4;  // 0.25 √(400) = 5
    CHECK_REL(system_dt(p, e), 4e-4, 1e-15);  // the acoustic cap
    p.lambda_c = 0;
    CHECK_REL(system_dt(p, e), 5e-3, 1e-15);  // dt_max
    e = StateExtrema{};  // no fluid, nothing moves
    CHECK_REL(system_dt(p, e), 5e-3, 1e-15);
}

/// bin_ticks(b) = 2^(40 − b): bin 0 (dt_max) is 2^40 ticks, each bin half the previous,
/// bin 40 one tick. Catches a 32-bit shift (overflow at bin 0), an off-by-one exponent and
/// a step that doubles instead of halving with the bin.
void bin_ticks_powers_of_two() {
    CHECK_EQ(bin_ticks(0), std::uint64_t{1099511627776});  // 2^40
    CHECK_EQ(bin_ticks(kTickBits), std::uint64_t{1});
    CHECK_EQ(bin_ticks(10), std::uint64_t{1073741824});  // 2^30
    for (int b = 0; b < kTickBits; ++b) CHECK_EQ(bin_ticks(b), 2 * bin_ticks(b + 1));
}

/// Under DFSPH the acoustic cap is off and the viscous bound λ_ν h/(c max(α, σ)) takes its
/// place: with h = 0.04, c = 20, α = 0.05, σ = 0.3 and λ_ν = 0.25 it is 0.25·0.04/(0.3·20) =
/// 1/600 s. Catches the acoustic cap left on under DFSPH (0.4 ms), the viscous bound applied
/// to WCSPH (a change of every WCSPH run), min(α, σ) for max, and λ_ν = 0 not meaning off.
void dfsph_viscous_bound_replaces_the_acoustic_cap() {
    SimParams p = params();
    p.viscosity = 0.05;
    p.boundary_friction = 0.3;
    p.lambda_nu = 0.25;
    CHECK_REL(viscous_dt(p), 1.0 / 600, 1e-14);
    CHECK_REL(capped_condition_dt(p, 0.0, 0.0), 0.2 * 0.04 / 20, 1e-15);  // wcsph: λ_c h/c
    p.pressure_solver = PressureSolver::Dfsph;
    CHECK_REL(capped_condition_dt(p, 0.0, 0.0), 1.0 / 600, 1e-14);        // dfsph: the viscous bound
    CHECK_REL(capped_condition_dt(p, 16.0, 0.0), 0.4 * 0.04 / 16, 1e-15); // the flow's, when smaller
    // Away from the walls (the individual schemes' particles without boundary neighbours) the
    // friction does not act: α alone, 0.25·0.04/(0.05·20) = 0.01 s, capped by dt_max
    CHECK_REL(viscous_dt(p, /*at_boundary=*/false), 0.01, 1e-14);
    CHECK_REL(capped_condition_dt(p, 0.0, 0.0, /*at_boundary=*/false), 5e-3, 1e-15);
    CHECK_REL(capped_condition_dt(p, 0.0, 0.0, /*at_boundary=*/true), 1.0 / 600, 1e-14);
    p.lambda_nu = 0;
    CHECK_REL(capped_condition_dt(p, 0.0, 0.0), 5e-3, 1e-15);             // off: dt_max
}

/// DFSPH's landing on an output time max_dt ahead: one step up to 1.25 dt, two equal ones up
/// to 2.25 dt, dt beyond, and max_dt when nearer than dt. Catches the sliver (dt, then
/// max_dt − dt), a stretch beyond 25%, and a landing that halves every step. (A scheme test: the
/// function lives with the global scheme; the other rules here are time_stepping.hpp's.)
void landing_without_a_sliver() {
    CHECK_REL(landing_dt(2.0, 1.5), 1.5, 1e-15);     // nearer than dt: land
    CHECK_REL(landing_dt(2.0, 2.05), 2.05, 1e-15);   // a 2.5% stretch, not 2 + 0.05
    CHECK_REL(landing_dt(2.0, 2.5), 2.5, 1e-15);     // 25%: still one step
    CHECK_REL(landing_dt(2.0, 2.6), 1.3, 1e-15);     // two equal steps
    CHECK_REL(landing_dt(2.0, 4.4), 2.0, 1e-15);     // 2.2 dt: dt now, then 1.2 dt in one step
    CHECK_REL(landing_dt(2.0, 4.6), 4.6 / 3, 1e-15); // 2.3 dt: three equal steps of 0.77 dt
    CHECK_REL(landing_dt(2.0, 10.0), 2.0, 1e-15);    // far: dt
    CHECK_REL(landing_dt(2.0, kInf), 2.0, 1e-15);    // no landing
}

}  // namespace

int main() {
    return itsph_test::run_tests({
        {"condition_dt_terms", condition_dt_terms},
        {"condition_dt_unbounded_terms_skipped", condition_dt_unbounded_terms_skipped},
        {"capped_condition_dt_caps", capped_condition_dt_caps},
        {"system_dt_schemes", system_dt_schemes},
        {"bin_ticks_powers_of_two", bin_ticks_powers_of_two},
        {"dfsph_viscous_bound_replaces_the_acoustic_cap", dfsph_viscous_bound_replaces_the_acoustic_cap},
        {"landing_without_a_sliver", landing_without_a_sliver},
    });
}
