#include "restitution/checkpoint.hpp"

#include "engine/checkpoint_io.hpp"

namespace restitution {

CheckpointInfo read_checkpoint(const std::filesystem::path& file) {
  engine::CheckpointReader reader(file);
  engine::LoadedCheckpoint loaded;
  engine::read_header(reader, loaded);
  CheckpointInfo info;
  info.solver = loaded.header.solver;
  info.version = loaded.version;
  info.isa = loaded.isa;
  info.chain = loaded.chain;
  info.velocity = info.solver == "hard" ? loaded.header.hard.velocity : loaded.header.soft.velocity;
  info.zeta = info.solver == "soft" ? loaded.header.soft.zeta : 0.0;
  info.spectrum_solver = loaded.spectrum.solver;
  info.precision = loaded.header.hard.precision;
  info.reference = loaded.header.hard.reference;
  info.engine = loaded.header.hard.engine;
  return info;
}

}  // namespace restitution
