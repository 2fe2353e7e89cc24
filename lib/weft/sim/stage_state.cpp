#include "weft/sim/stage_state.hpp"

#include "weft/core/byte_stream.hpp"

namespace weft::sim {

std::string write_stage_state(const StageState& state) {
  ByteWriter out;
  response::write_attachments(state.zones, out);
  proximity::write_pair_list(state.pairs, out);
  return out.bytes();
}

StageState read_stage_state(const std::string& bytes, const std::string& what) {
  ByteReader in(bytes, what);
  StageState state;
  state.zones = response::read_attachments(in);
  state.pairs = proximity::read_pair_list(in);
  if (!in.is_done()) in.damaged();
  return state;
}

}  // namespace weft::sim
