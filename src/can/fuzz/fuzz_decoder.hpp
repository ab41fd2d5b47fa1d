#pragma once
// The frame and transfer decoder entry point shared by the libFuzzer target (fuzz_decoder_main.cpp,
// LFC_FUZZ=ON) and the regression test that replays tests/can/fuzz-regressions/ in every build.

#include <cstddef>
#include <cstdint>

namespace lfc::dronecan {

/// Feeds arbitrary bytes through everything that parses bus input: the candump text parser
/// (the input as lines), and, reading the input as a stream of binary frames (4 bytes ID,
/// 1 byte flags/length, up to 8 data bytes, 2 bytes time step), the Reassembler and every
/// message decoder. Must never crash, hang or read out of bounds; returns 0.
int fuzz_decoder_one_input(const std::uint8_t* data, std::size_t size) noexcept;

}  // namespace lfc::dronecan
