#pragma once
// The few operations the coupling schemes need on the protocol's interface data
// (fsi::InterfaceData, fsi/interface_data.hpp): layout comparison and checkpoint bytes.
#include <cstddef>
#include <string>

#include "fsi/interface_data.hpp"

namespace fsi::coupling {

using fsi::InterfaceData;

// Same point count and the same fields with the same components (values may differ).
bool same_layout(const InterfaceData& a, const InterfaceData& b);
// Bytes for checkpoints (bitwise exact), and back.
void append_bytes(const InterfaceData& data, std::string& bytes);
InterfaceData read_bytes(const std::string& bytes, std::size_t& offset);

}  // namespace fsi::coupling
