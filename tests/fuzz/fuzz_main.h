#pragma once
// The driver shared by Simplicia's fuzz targets. Each target defines fuzzOne(data, size), which returns normally
// for any input and calls fuzzFailure() (which aborts) when a property is violated.
//  - With no argument: reads one input from stdin, as afl-fuzz gives it (tests/fuzz/run.sh builds the targets
//    with afl-g++, whose classic instrumentation has a fork server but no persistent mode).
//  - With arguments: replays every file named, or every file of each folder named (the seed corpus, a crash
//    found by afl-fuzz); ctest runs it on tests/fuzz/corpus/<target>.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace simplicia::fuzz {

void fuzzOne(const std::uint8_t* data, std::size_t size);

[[noreturn]] inline void fuzzFailure(const std::string& what)
{
    std::fprintf(stderr, "fuzz: property violated: %s\n", what.c_str());
    std::abort();
}

inline int replay(int argc, char** argv)
{
    std::vector<std::filesystem::path> files;
    for (int i = 1; i < argc; ++i) {
        const std::filesystem::path p(argv[i]);
        if (std::filesystem::is_directory(p)) {
            for (const auto& e : std::filesystem::recursive_directory_iterator(p)) {
                if (e.is_regular_file()) {
                    files.push_back(e.path());
                }
            }
        } else {
            files.push_back(p);
        }
    }
    if (files.empty()) {
        std::fprintf(stderr, "usage: %s [FILE|DIR...] (replays inputs; with none, reads one from stdin)\n", argv[0]);
        return 2;
    }
    for (const auto& f : files) {
        std::ifstream in(f, std::ios::binary);
        const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
        fuzzOne(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
    }
    std::printf("fuzz: replayed %zu inputs, no property violated\n", files.size());
    return 0;
}

} // namespace simplicia::fuzz

int main(int argc, char** argv)
{
    if (argc < 2) {
        // afl-fuzz's way: one input on stdin per run (the fork server forks before main).
        const std::vector<char> bytes((std::istreambuf_iterator<char>(std::cin)), std::istreambuf_iterator<char>());
        simplicia::fuzz::fuzzOne(reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
        return 0;
    }
    return simplicia::fuzz::replay(argc, argv);
}
