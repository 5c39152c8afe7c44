// Reading what a synth run wrote, and finding the shipped task files, in integration tests
// (which define SYNTH_SOURCE_DIR).
#pragma once

#include "src/io/file_util.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace synth::testing {

// A file of tasks/ in the source tree.
inline std::string TaskPath(const char* name) {
  return std::string(SYNTH_SOURCE_DIR) + "/tasks/" + name;
}

// DIR/summary.json; a test failure (and an empty object) when it cannot be read.
inline nlohmann::json ReadSummary(const std::filesystem::path& dir) {
  const Expected<std::string> text = ReadTextFile((dir / "summary.json").string());
  EXPECT_TRUE(text.has_value()) << (dir / "summary.json");
  return text ? nlohmann::json::parse(*text) : nlohmann::json::object();
}

}  // namespace synth::testing
