#pragma once
#include <cstddef>
#include <functional>

namespace simplicia {

/// Number of worker threads Simplicia uses (the hardware's, or SIMPLICIA_THREADS when set; at least 1).
int workerCount();

/// Calls fn(begin, end) on contiguous chunks of [0, n), in parallel on workerCount() threads, and waits.
/// Chunks are at least minChunk long, so tiny jobs stay on the calling thread.
void parallelFor(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn, std::size_t minChunk = 1);

} // namespace simplicia
