#include "core/parallel.h"

#include <algorithm>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

namespace simplicia {

int workerCount()
{
    static const int count = [] {
        if (const char* env = std::getenv("SIMPLICIA_THREADS")) {
            const int n = std::atoi(env);
            if (n > 0) {
                return n;
            }
        }
        return std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    }();
    return count;
}

void parallelFor(std::size_t n, const std::function<void(std::size_t, std::size_t)>& fn, std::size_t minChunk)
{
    if (n == 0) {
        return;
    }
    const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(workerCount()),
                                                      std::max<std::size_t>(1, n / std::max<std::size_t>(1, minChunk)));
    if (workers <= 1) {
        fn(0, n);
        return;
    }
    std::vector<std::thread> threads;
    threads.reserve(workers - 1);
    const std::size_t chunk = (n + workers - 1) / workers;
    for (std::size_t w = 1; w < workers; ++w) {
        const std::size_t begin = w * chunk;
        const std::size_t end = std::min(n, begin + chunk);
        if (begin < end) {
            threads.emplace_back([&fn, begin, end] { fn(begin, end); });
        }
    }
    fn(0, std::min(n, chunk));
    for (auto& t : threads) {
        t.join();
    }
}

} // namespace simplicia
