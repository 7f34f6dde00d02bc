// Files around a test's real processes: a fresh directory per test and domain, a file's text, a shipped
// config copied with its relative paths made absolute, and the last lines of every part's log after a failure.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace vdt::testing {

// <temp>/<name>-<pid>-<domain>, emptied and created: parallel tests on other domains never share one.
std::filesystem::path fresh_temp_dir(const std::string& name);

// The whole file; empty if it cannot be read.
std::string read_text(const std::filesystem::path& file);

// config/<name> of the source tree, each `from` replaced by its `to`, written to dir/<name>; returns that path.
std::filesystem::path copy_config(const std::filesystem::path& dir, const std::string& name,
                                  const std::vector<std::pair<std::string, std::string>>& substitutions);

// The last `lines` lines of every *.log in dir, each under a "--- <file> (last N lines)" heading.
std::string log_tails(const std::filesystem::path& dir, std::size_t lines = 25);

}  // namespace vdt::testing
