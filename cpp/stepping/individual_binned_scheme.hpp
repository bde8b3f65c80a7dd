// itsph — Algorithm 1 with steps in power-of-two bins below dt_max (Saitoh & Makino 2009).
//
// A step grows at most ×2 and only at a synchronisation point, is at most 4× the
// smallest of its neighbours', and a sleeping particle whose neighbours need a much
// smaller step is woken at the next point of its shortened step. Time is counted in
// ticks of dt_max / 2^kTickBits, so activity is decided in exact integer arithmetic.
// Everything else is IndividualScheme's step.
#pragma once

#include "stepping/individual_scheme.hpp"
#include "stepping/time_stepping.hpp"

namespace itsph {

class IndividualBinnedScheme : public IndividualScheme {
   public:
    IndividualBinnedScheme(const SimParams& params, const std::vector<Vec3>& x, const std::vector<Vec3>& v);

    Real advance_clock(Real t, Real dt) override;
    void permute(const std::vector<Index>& order) override;
    void keep(const std::vector<Index>& kept) override;
    void save(FieldSet& out) const override;
    void check(const FieldSet& in, std::size_t particles) const override;
    void restore(const FieldSet& in) override;

    const BinState& bins() const { return m_bins; }

   protected:
    void select_active_rows(World& world) override;        // line 2: due_tick ≤ tick
    Real system_step(World& world, Real max_dt) override;  // lines 17–18 with bins
    void restart(std::size_t i, Real t_next) override;
    Real commit_horizon(Index i, Real dt) override;        // to the due tick
    Real time_to_update(Index j, Real t, Real dt) const override;  // to the due tick

   private:
    Real tick_seconds() const { return std::ldexp(m_dt_max, -kTickBits); }  ///< one tick [s]

    BinState m_bins;
    Real m_dt_max;
    std::uint64_t m_tick = 0;       ///< the time in ticks of dt_max / 2^kTickBits
    std::uint64_t m_next_tick = 0;  ///< the tick at the end of the current step
    std::vector<std::uint8_t> m_bin_scratch;
};

}  // namespace itsph
