// Helpers shared by the tests that load real plugins from the build tree.
#pragma once

#include <stdlib.h>

#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "run/plugin_loader.hpp"

namespace srse::test {

inline std::filesystem::path source_dir() { return SRSE_SOURCE_DIR; }

/// Built with AddressSanitizer (scripts/test's ASan+UBSan tree), where a step costs about eight
/// times as much: experiment tests run smaller there where their claims hold at that size.
#if defined(__SANITIZE_ADDRESS__)
#define SRSE_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define SRSE_TEST_SANITIZED 1
#endif
#endif
#ifndef SRSE_TEST_SANITIZED
#define SRSE_TEST_SANITIZED 0
#endif
inline constexpr bool kSanitized = SRSE_TEST_SANITIZED;

/// The standard output of the shell command line `srse ARGS`; throws (failing the test) when
/// it cannot be started or does not exit with status 0.
inline std::string srse_output(const std::string& args) {
  const std::string cmd = std::string(SRSE_EXE) + " " + args;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) throw std::runtime_error("cannot start: " + cmd);
  std::string out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  if (::pclose(p) != 0) throw std::runtime_error("failed: " + cmd);
  return out;
}
inline std::filesystem::path latent_maze() { return source_dir() / "worlds" / "latent-33.maze"; }

/// A directory of this process's own, removed with its contents at the end of the test: a fixed
/// name in /tmp would collide between concurrent runs of the tests.
struct PrivateDir {
  std::string path = (std::filesystem::temp_directory_path() / "srse-test-XXXXXX").string();
  PrivateDir() {
    if (::mkdtemp(path.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  }
  ~PrivateDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
  PrivateDir(const PrivateDir&) = delete;
  PrivateDir& operator=(const PrivateDir&) = delete;
};

/// worlds/latent-33.maze, opened: what a test's animat is made from.
inline std::shared_ptr<const WorldSource> latent_source() { return WorldSource::open(latent_maze()); }

}  // namespace srse::test
