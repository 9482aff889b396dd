#pragma once
// The benchmarks' main: Google Benchmark's, with the heap set up as the simplicia executable sets it.
#include "core/image.h"

#include <benchmark/benchmark.h>

namespace simplicia::bench {

/// Google Benchmark's main after the heap is set up as the simplicia executable sets it.
inline int runBenchmarks(int argc, char** argv)
{
    simplicia::configureHeapForRendering();
    benchmark::Initialize(&argc, argv);
    if (benchmark::ReportUnrecognizedArguments(argc, argv)) {
        return 1;
    }
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    return 0;
}

} // namespace simplicia::bench

#define SIMPLICIA_BENCHMARK_MAIN()                                                                                     \
    int main(int argc, char** argv)                                                                                    \
    {                                                                                                                  \
        return simplicia::bench::runBenchmarks(argc, argv);                                                            \
    }
