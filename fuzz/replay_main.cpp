// SPDX-License-Identifier: MIT
/// \file replay_main.cpp
/// Runs the fuzz target on files (or every file of directories) without libFuzzer, with any compiler, and prints
/// the time of each input: `fuzz_solve_replay fuzz/corpus` or `fuzz_solve_replay crash-1234`.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {
int run(const std::filesystem::path& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) {
    std::fprintf(stderr, "cannot read %s\n", path.string().c_str());
    return 1;
  }
  const std::vector<char> bytes{std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>()};
  const auto start = std::chrono::steady_clock::now();
  LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  std::fprintf(stderr, "%10.3f ms  %6zu bytes  %s\n", ms, bytes.size(), path.string().c_str());
  return 0;
}
}  // namespace

int main(int argc, char** argv) {
  int failures = 0;
  for (int k = 1; k < argc; ++k) {
    const std::filesystem::path arg(argv[k]);
    if (std::filesystem::is_directory(arg)) {
      std::vector<std::filesystem::path> files;
      for (const auto& entry : std::filesystem::directory_iterator(arg))
        if (entry.is_regular_file()) files.push_back(entry.path());
      std::sort(files.begin(), files.end());
      for (const auto& f : files) failures += run(f);
    } else {
      failures += run(arg);
    }
  }
  return failures == 0 ? 0 : 1;
}
