// io/payload_codec.hpp — Cereal encoding of payload values (private to src/io).
#pragma once

#include <sstream>

#include "io/checkpoint.hpp"
#include "io/state_archive.hpp"

namespace srse {

/// A checkpoint's payload: as read (an AnimatState), or as written from a running animat (an
/// AnimatView, which copies nothing of its agent).
template <class State>
struct BasicCheckpointPayload {
  RunConfig run;
  State animat;
};
using CheckpointPayload = BasicCheckpointPayload<AnimatState>;
using CheckpointPayloadView = BasicCheckpointPayload<AnimatView>;

template <class A, class State>
void serialize(A& ar, BasicCheckpointPayload<State>& p, std::uint32_t version) {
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

CEREAL_CLASS_VERSION(srse::RunConfig, 2)
CEREAL_CLASS_VERSION(srse::Phase, 1)
CEREAL_CLASS_VERSION(srse::CheckpointPayload, 1)
CEREAL_CLASS_VERSION(srse::CheckpointPayloadView, 1)
