#include "core/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <pthread.h>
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

namespace {

// workerCount() - 1 threads kept for the process, which take chunks 1, 2, .. of one parallelFor at a time while its
// caller takes chunk 0. A thread made and joined per call costs about 55 us on a virtual machine (its stack's pages
// are given back and faulted in again), and a clip's frame made about ten such calls. One job at a time: a call made
// while the pool is busy (from another thread, or nested inside a job) is told so and runs its own threads.
class WorkerPool {
public:
    // Made on first use and never destroyed: its threads wait for work until the process ends (no join at exit,
    // and a parallelFor in another static object's destructor still finds it).
    static WorkerPool& instance()
    {
        static WorkerPool* const pool = new WorkerPool;
        return *pool;
    }

    // Chunk w of `fn` is [w chunk, min(n, (w + 1) chunk)), w < workers (<= workerCount()). False, having done
    // nothing, when another job holds the pool.
    bool run(std::size_t workers, std::size_t chunk, std::size_t n,
             const std::function<void(std::size_t, std::size_t)>& fn)
    {
        bool idle = false;
        if (workers > m_threads + 1 || s_forked.load() || !m_busy.compare_exchange_strong(idle, true)) {
            return false;
        }
        {
            const std::lock_guard lock(m_mutex);
            m_fn = &fn;
            m_n = n;
            m_chunk = chunk;
            m_workers = workers;
            m_remaining = workers - 1;
            ++m_generation;
        }
        m_start.notify_all();
        // The workers hold `fn` until they are done: an exception from the caller's chunk waits for them, frees the
        // pool and then goes on to the caller.
        std::exception_ptr error;
        try {
            fn(0, std::min(n, chunk));
        } catch (...) {
            error = std::current_exception();
        }
        {
            std::unique_lock lock(m_mutex);
            m_done.wait(lock, [&] { return m_remaining == 0; });
            m_fn = nullptr;
        }
        m_busy.store(false);
        if (error) {
            std::rethrow_exception(error);
        }
        return true;
    }

private:
    WorkerPool()
    {
        // A child of fork() has none of the pool's threads: it makes its own (an exec'd child never gets here).
        pthread_atfork(nullptr, nullptr, [] { s_forked.store(true); });
        const int threads = workerCount() - 1;
        for (int w = 1; w <= threads; ++w) {
            std::thread([this, w] { loop(static_cast<std::size_t>(w)); }).detach();
            ++m_threads;
        }
    }

    void loop(std::size_t index)
    {
        std::uint64_t seen = 0;
        std::unique_lock lock(m_mutex);
        for (;;) {
            m_start.wait(lock, [&] { return m_generation != seen; });
            seen = m_generation;
            if (index >= m_workers) {
                continue; // this job has fewer chunks than the pool has threads
            }
            const std::function<void(std::size_t, std::size_t)>& fn = *m_fn;
            const std::size_t begin = index * m_chunk, end = std::min(m_n, begin + m_chunk);
            lock.unlock();
            if (begin < end) {
                fn(begin, end);
            }
            lock.lock();
            if (--m_remaining == 0) {
                m_done.notify_one();
            }
        }
    }

    static inline std::atomic<bool> s_forked{false};
    std::atomic<bool> m_busy{false};
    std::mutex m_mutex;
    std::condition_variable m_start, m_done;
    const std::function<void(std::size_t, std::size_t)>* m_fn = nullptr;
    std::size_t m_n = 0, m_chunk = 0, m_workers = 0, m_remaining = 0;
    std::uint64_t m_generation = 0;
    std::size_t m_threads = 0;
};

} // namespace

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
    const std::size_t chunk = (n + workers - 1) / workers;
    if (WorkerPool::instance().run(workers, chunk, n, fn)) {
        return;
    }
    // The pool is busy (a nested or concurrent call): threads of this call's own, with the same chunks.
    std::vector<std::thread> threads;
    threads.reserve(workers - 1);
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
