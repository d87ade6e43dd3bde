#pragma once
// Samples a faulty or hostile peer could send (issue 9, "Bad input"): type-correct CDR — every
// one decodes as its type — whose values no node may act on, made from nothing but the type's
// IDL, so one generator covers every topic. Each sample carries its class of absurdity in every
// field it can: the stamps (any member named t_ns, stamp, sec or nanosec, at any depth) always
// far in the future or the past, so a node that checks nothing but the stamp rejects it too.
// Also raw garbage: random bytes that are not CDR of anything.
#include <cstdint>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "mav_introspection/idl_types.hpp"

namespace mav::introspection {

enum class Absurdity : std::uint8_t {
  kNonFinite,   ///< every float NaN or ±infinity
  kHuge,        ///< every integer its type's maximum (a 4e9-pixel width), floats ±1e30
  kWrongSizes,  ///< sizes and counts that disagree with the data that comes with them
  kFarStamps,   ///< plausible values, stamps 100 years away (in either direction)
};
inline constexpr int kAbsurdityCount = 4;

std::string_view absurdity_name(Absurdity a);

struct AbsurdSampleOptions {
  /// Longest sequence or string written (a sample must stay small enough to send at high rate;
  /// a sequence the type bounds lower gets its bound).
  std::uint32_t max_sequence_elements = 64;
  /// Written into every `vehicle_id` (but in kHuge samples), so that a sample gets past a node's
  /// vehicle check to its value checks; empty: random like any string.
  std::string vehicle_id;
};

/// Little-endian CDR (encapsulation 00 01 00 00, then the body aligned to its own start) of
/// `type` (from a SchemaSet) filled with values of class `absurdity`; `rng` picks the rest.
std::vector<std::uint8_t> absurd_sample(const StructType& type, Absurdity absurdity, std::mt19937_64& rng,
                                        const AbsurdSampleOptions& options = {});

/// Random bytes of a random length in [0, max_bytes]: now with a valid encapsulation header (the
/// body is then garbage for the type), now with none.
std::vector<std::uint8_t> garbage_bytes(std::mt19937_64& rng, std::size_t max_bytes = 2048);

}  // namespace mav::introspection
