// libFuzzer target for the DroneCAN frame and transfer decoder (built when LFC_FUZZ=ON, clang).
#include <cstddef>
#include <cstdint>

#include "fuzz_decoder.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lfc::dronecan::fuzz_decoder_one_input(data, size);
}
