#pragma once
// The hard wall's engines behind hard_wall() (hard_wall.hpp); what they share is in
// hard_wall_run.hpp. Each returns the public solver's result, so this header includes
// hard_wall.hpp (tests/include_graph.py names the engine files that may).
#include "engine/checkpoint_io.hpp"
#include "restitution/chain.hpp"
#include "restitution/hard_wall.hpp"
#include "restitution/observer.hpp"
#include "restitution/spectrum.hpp"

namespace restitution::engine {

// Event-driven normal modes (modes_engine.cpp): Eqs. 11-13 impact by impact, O(n) per impact.
// `header` is what its checkpoints begin with (the options' section included); `resume`, when
// given, holds the state to continue from (right after the options' section).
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
