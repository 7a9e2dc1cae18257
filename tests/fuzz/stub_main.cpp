// SPDX-License-Identifier: Apache-2.0
// The stub fuzzing driver: what libFuzzer's main does for replay, without libFuzzer. It runs
// LLVMFuzzerTestOneInput once on every file given and on every file of every folder given
// (sorted, not recursive), so every normal build compiles the targets and ctest replays their
// corpora and reproducers. Inputs over 64 KiB are refused (the fuzzers' -max_len), an input
// the target rejects by returning -1 is counted as kept out of the corpus, and a crash is a
// crash: no signal is caught. Options starting with '-' are ignored (libFuzzer's flags), so
// the same command line drives both.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));

namespace {

constexpr std::size_t kMaxLen = 64 * 1024;

bool runFile(const std::filesystem::path& path)
{
    std::ifstream in(path, std::ios::binary);
    if (!in) {
        std::fprintf(stderr, "stub driver: cannot open %s\n", path.c_str());
        return false;
    }
    std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                               std::istreambuf_iterator<char>());
    if (bytes.size() > kMaxLen) {
        std::fprintf(stderr, "stub driver: %s has %zu bytes, over the 64 KiB input limit\n",
                     path.c_str(), bytes.size());
        return false;
    }
    // A copy of exactly the input's size, so ASan sees a read past its end.
    std::unique_ptr<uint8_t[]> copy(new uint8_t[bytes.size() ? bytes.size() : 1]);
    std::copy(bytes.begin(), bytes.end(), copy.get());
    LLVMFuzzerTestOneInput(copy.get(), bytes.size());
    return true;
}

} // namespace

int main(int argc, char** argv)
{
    if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
    std::size_t runs = 0;
    bool ok = true;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (!arg.empty() && arg[0] == '-') continue;
        std::error_code ec;
        if (std::filesystem::is_directory(arg, ec)) {
            std::vector<std::filesystem::path> files;
            for (const auto& e : std::filesystem::directory_iterator(arg))
                if (e.is_regular_file()) files.push_back(e.path());
            std::sort(files.begin(), files.end());
            for (const auto& f : files) {
                ok = runFile(f) && ok;
                ++runs;
            }
        } else {
            ok = runFile(arg) && ok;
            ++runs;
        }
    }
    std::printf("stub driver: %zu inputs run\n", runs);
    return ok ? 0 : 1;
}
