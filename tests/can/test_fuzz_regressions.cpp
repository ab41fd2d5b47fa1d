// Replays every input kept in tests/can/fuzz-regressions/ (seeds and any crash the fuzzer ever
// found) through the decoder entry point of the libFuzzer target; runs in every build.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz_decoder.hpp"

namespace {

TEST(FuzzRegressions, EveryKeptInputDecodesWithoutCrashing) {
  const std::filesystem::path dir = LFC_FUZZ_REGRESSIONS_DIR;
  ASSERT_TRUE(std::filesystem::is_directory(dir)) << dir;
  std::size_t n = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (!entry.is_regular_file()) continue;
    std::ifstream f(entry.path(), std::ios::binary);
    const std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_EQ(lfc::dronecan::fuzz_decoder_one_input(bytes.data(), bytes.size()), 0) << entry.path();
    ++n;
  }
  EXPECT_GT(n, 0u) << "no inputs in " << dir;
}

}  // namespace
