// io/payload_codec.hpp — Cereal encoding of payload values (private to src/io).
#pragma once

#include <sstream>

#include "io/checkpoint.hpp"
#include "io/state_archive.hpp"

namespace srse {

struct CheckpointPayload {
  RunConfig run;
  AnimatState animat;
};

template <class A>
void save(A& ar, const RunConfig& r, std::uint32_t) {
  namespace sa = state_archive;
  sa::save_bytes(ar, r.world_file);
  sa::save_bytes(ar, r.plugin);
  ar(std::uint64_t(r.world_params.size()));
  for (const auto& [k, v] : r.world_params) {
    sa::save_bytes(ar, k);
    sa::save_bytes(ar, v);
  }
  ar(r.seed, r.trials);
  sa::save_bytes(ar, r.goal);
  ar(r.goal_from_trial, r.max_steps, r.checkpoint_every);
  sa::save_bytes(ar, r.checkpoint_path);
}
template <class A>
void load(A& ar, RunConfig& r, std::uint32_t version) {
  namespace sa = state_archive;
  sa::check_version<A>(version, "run");
  sa::load_bytes(ar, r.world_file);
  sa::load_bytes(ar, r.plugin);
  const std::uint64_t n = sa::load_count(ar, 16);
  r.world_params.resize(n);
  for (auto& [k, v] : r.world_params) {
    sa::load_bytes(ar, k);
    sa::load_bytes(ar, v);
  }
  ar(r.seed, r.trials);
  sa::load_bytes(ar, r.goal);
  ar(r.goal_from_trial, r.max_steps, r.checkpoint_every);
  sa::load_bytes(ar, r.checkpoint_path);
}

template <class A>
void serialize(A& ar, CheckpointPayload& p, std::uint32_t version) {
  state_archive::check_version<A>(version, "checkpoint");
  ar(p.run, p.animat);
}

namespace payload {

template <class T>
std::string encode(const T& value) {
  std::ostringstream out(std::ios::binary);
  {
    cereal::PortableBinaryOutputArchive ar(out,
                                           cereal::PortableBinaryOutputArchive::Options::LittleEndian());
    ar(value);
  }
  return std::move(out).str();
}

template <class T>
T decode(std::string_view bytes, const char* what) {
  std::istringstream in(std::string(bytes), std::ios::binary);
  T value{};
  try {
    CheckedInputArchive ar(in, bytes.size());
    ar(value);
    if (ar.bytes_left() != 0)
      throw FormatError("payload: " + std::to_string(ar.bytes_left()) + " bytes after the " + what +
                        " state");
  } catch (const cereal::Exception& e) {
    throw FormatError(std::string("payload: ") + what + " state is malformed: " + e.what());
  }
  return value;
}

}  // namespace payload

}  // namespace srse

CEREAL_CLASS_VERSION(srse::RunConfig, 1)
CEREAL_CLASS_VERSION(srse::CheckpointPayload, 1)
