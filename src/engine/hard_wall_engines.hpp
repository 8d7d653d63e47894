#pragma once
// The hard wall's engines behind hard_wall() (hard_wall.hpp), and what they share.
#include "engine/checkpoint_io.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {

// The options with their automatic values filled in for the chain.
HardWallOptions resolved(const HardWallOptions& options, const Chain& chain);

// The scalars of a result from its impact lists and the final state.
void finish(HardWallResult& result, const Chain& chain, double velocity, double energy_start,
            double energy_end, double internal_energy, double cm_velocity);

// Event-driven normal modes (modes_engine.cpp): Eqs. 11-13 impact by impact, O(n) per impact.
// `header` is what its checkpoints say about the run; `resume`, when given, holds the state to
// continue from (right after the header).
template <class Real>
HardWallResult modes_engine(const Chain& chain, const Spectrum& spectrum,
                            const HardWallOptions& options, Observer* observer,
                            const CheckpointHeader& header, CheckpointReader* resume);
extern template HardWallResult modes_engine<double>(const Chain&, const Spectrum&,
                                                    const HardWallOptions&, Observer*,
                                                    const CheckpointHeader&, CheckpointReader*);
extern template HardWallResult modes_engine<long double>(const Chain&, const Spectrum&,
                                                         const HardWallOptions&, Observer*,
                                                         const CheckpointHeader&,
                                                         CheckpointReader*);

// Particle 1's causal convolution (convolution_engine.cpp): O(n log^2 n) per run, O(n) memory.
HardWallResult convolution_engine(const Chain& chain, const Spectrum& spectrum,
                                  const HardWallOptions& options, Observer* observer,
                                  const CheckpointHeader& header, CheckpointReader* resume);

}  // namespace restitution::engine
