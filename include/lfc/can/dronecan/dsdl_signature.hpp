#pragma once
// DSDL v0 data type signatures, computed "the standard way" (DroneCAN specification, DSDL
// chapter; pydronecan's CompoundType.get_data_type_signature):
//  1. normalize the definition: first line the full type name, then one line per field in
//     order, "<cast mode> <type>[array] <name>" (cast mode "saturated" unless "truncated" is
//     written), void fields as "voidN", nested types by full name; comments, blank lines and
//     constants are dropped ("@union" kept);
//  2. DSDL signature = CRC-64-WE of that text;
//  3. data type signature = the DSDL signature extended, for every field of a nested compound
//     type (or array of one) in order, with that type's data type signature and then the value
//     so far (both 8 bytes, little-endian).
//
// Start-up / tooling code only (allocates, throws std::invalid_argument naming the line); the
// resulting constants live in messages.hpp and are checked by tests against the .uavcan files.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace lfc::dronecan {

struct DsdlDefinition {
  std::string full_name;                ///< e.g. "uavcan.protocol.NodeStatus"
  std::string normalized;               ///< the normalized text hashed by the DSDL signature
  std::vector<std::string> nested;      ///< full names of nested compound field types, in field order
};

/// Normalizes a message definition. `full_name` is namespace + short name (the file name
/// without the optional "DTID." prefix and ".uavcan"). Throws std::invalid_argument with
/// "<full_name>:<line>: <reason>" on a line it cannot read (service types are not supported).
DsdlDefinition normalize_dsdl(std::string_view full_name, std::string_view text);

/// CRC-64-WE of the normalized text.
std::uint64_t dsdl_signature(const DsdlDefinition& def) noexcept;

/// Data type signature; `nested_signatures[i]` is the data type signature of `def.nested[i]`.
/// Throws std::invalid_argument when the counts differ.
std::uint64_t data_type_signature(const DsdlDefinition& def, std::span<const std::uint64_t> nested_signatures);

}  // namespace lfc::dronecan
