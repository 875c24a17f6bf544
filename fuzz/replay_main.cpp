// Replays fuzz inputs through a target's LLVMFuzzerTestOneInput without
// libFuzzer, so that the seed corpus and every crash found stay regression
// tests in the ordinary (gcc) build. Arguments are files or folders; a
// folder is replayed file by file in name order, and a missing folder is
// skipped (regression folders exist only once something was found). It
// fails if it replays nothing, so an emptied corpus cannot pass unnoticed.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace {

bool replay(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", file.c_str());
    return false;
  }
  const std::vector<char> bytes{std::istreambuf_iterator<char>(in),
                                std::istreambuf_iterator<char>()};
  // A copy on the heap of exactly the input's size, as libFuzzer passes it,
  // so a read past the end is a read past an allocation.
  std::vector<uint8_t> data(bytes.begin(), bytes.end());
  std::fprintf(stderr, "replay: %s (%zu bytes)\n", file.c_str(), data.size());
  LLVMFuzzerTestOneInput(data.data(), data.size());
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  namespace fs = std::filesystem;
  int64_t replayed = 0;
  bool ok = true;
  for (int i = 1; i < argc; ++i) {
    const fs::path arg = argv[i];
    if (!fs::exists(arg)) {
      std::fprintf(stderr, "replay: %s does not exist; skipped\n", arg.c_str());
      continue;
    }
    std::vector<fs::path> files;
    if (fs::is_directory(arg)) {
      for (const auto& entry : fs::directory_iterator(arg))
        if (entry.is_regular_file()) files.push_back(entry.path());
      std::sort(files.begin(), files.end());
    } else {
      files.push_back(arg);
    }
    for (const auto& f : files) {
      ok = replay(f) && ok;
      ++replayed;
    }
  }
  std::fprintf(stderr, "replay: %lld inputs\n", static_cast<long long>(replayed));
  if (replayed == 0) {
    std::fprintf(stderr, "replay: no inputs at all; the corpus is missing\n");
    return 1;
  }
  return ok ? 0 : 1;
}
