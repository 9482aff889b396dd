// parallelFor and its pool of kept threads (core/parallel.h): every index exactly once, in the chunks the call
// promises, from nested calls, from two threads at once and from a child of fork().
#include "core/parallel.h"

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <algorithm>
#include <cstddef>
#include <memory>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <utility>
#include <vector>

using namespace simplicia;

namespace {

// Counts of how many times each index of [0, n) was visited, and the chunks the calls were given.
struct Visits {
    std::vector<std::atomic<int>> count;
    std::mutex lock;
    std::set<std::pair<std::size_t, std::size_t>> chunks;
    explicit Visits(std::size_t n)
        : count(n)
    {}
    void operator()(std::size_t begin, std::size_t end)
    {
        for (std::size_t i = begin; i < end; ++i) {
            ++count[i];
        }
        const std::lock_guard guard(lock);
        chunks.insert({begin, end});
    }
    bool eachOnce() const
    {
        for (const auto& c : count) {
            if (c.load() != 1) {
                return false;
            }
        }
        return true;
    }
};

} // namespace

// The chunks are contiguous, at most workerCount() of them, each but the last ceil(n / workers) long, at least
// minChunk long, and cover [0, n) once; again and again (the pool's threads are reused).
TEST(Parallel, EveryIndexOnceInThePromisedChunks)
{
    for (int round = 0; round < 200; ++round) {
        const std::size_t n = 1 + static_cast<std::size_t>(round) * 37;
        const std::size_t minChunk = round % 3 == 0 ? 1 : 64;
        Visits v(n);
        parallelFor(
            n, [&](std::size_t b, std::size_t e) { v(b, e); }, minChunk);
        ASSERT_TRUE(v.eachOnce()) << "n " << n;
        const std::size_t workers =
            std::min<std::size_t>(static_cast<std::size_t>(workerCount()), std::max<std::size_t>(1, n / minChunk));
        const std::size_t chunk = (n + workers - 1) / workers;
        std::size_t expect = 0;
        for (const auto& [b, e] : v.chunks) {
            EXPECT_EQ(b, expect);
            EXPECT_EQ(e, std::min(n, b + chunk));
            expect = e;
        }
        EXPECT_EQ(expect, n);
        EXPECT_LE(v.chunks.size(), workers);
    }
}

// A parallelFor inside a chunk of another, and two threads calling parallelFor at once: each call still visits its
// own indices once (the calls the busy pool turns away make their own threads).
TEST(Parallel, NestedAndConcurrentCallsEachVisitTheirIndicesOnce)
{
    Visits outer(64);
    std::vector<Visits*> inner;
    std::vector<std::unique_ptr<Visits>> owned;
    for (int k = 0; k < 64; ++k) {
        owned.push_back(std::make_unique<Visits>(1000));
        inner.push_back(owned.back().get());
    }
    parallelFor(64, [&](std::size_t b, std::size_t e) {
        outer(b, e);
        for (std::size_t k = b; k < e; ++k) {
            parallelFor(1000, [&, k](std::size_t ib, std::size_t ie) { (*inner[k])(ib, ie); });
        }
    });
    EXPECT_TRUE(outer.eachOnce());
    for (const Visits* v : inner) {
        EXPECT_TRUE(v->eachOnce());
    }
    std::vector<std::unique_ptr<Visits>> results;
    for (int t = 0; t < 4; ++t) {
        results.push_back(std::make_unique<Visits>(5000));
    }
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t) {
        threads.emplace_back([&, t] {
            for (int r = 0; r < 50; ++r) {
                Visits v(5000);
                parallelFor(5000, [&](std::size_t b, std::size_t e) { v(b, e); });
                if (!v.eachOnce()) {
                    return; // results[t] stays unvisited: the check below fails
                }
            }
            parallelFor(5000, [&](std::size_t b, std::size_t e) { (*results[static_cast<std::size_t>(t)])(b, e); });
        });
    }
    for (std::thread& t : threads) {
        t.join();
    }
    for (const auto& v : results) {
        EXPECT_TRUE(v->eachOnce());
    }
}

// An exception from the caller's own chunk reaches the caller only once the other chunks are done (they use the
// job's function, which the caller's unwinding destroys), and the pool is free again afterwards: the next call's
// second chunk runs on the same kept thread as before the exception.
TEST(Parallel, AnExceptionInTheCallersChunkWaitsForTheOthersAndFreesThePool)
{
    if (workerCount() < 2) { // one worker: parallelFor runs on the calling thread alone, and the exception is its
        EXPECT_THROW(parallelFor(2, [](std::size_t, std::size_t) { throw std::runtime_error("chunk"); }),
                     std::runtime_error);
        return;
    }
    const auto secondChunksThread = [] {
        std::thread::id id;
        std::mutex lock;
        parallelFor(2, [&](std::size_t b, std::size_t) {
            if (b == 1) {
                const std::lock_guard guard(lock);
                id = std::this_thread::get_id();
            }
        });
        return id;
    };
    const std::thread::id kept = secondChunksThread();
    std::atomic<bool> otherDone{false};
    EXPECT_THROW(parallelFor(2,
                             [&](std::size_t b, std::size_t) {
                                 if (b == 0) {
                                     throw std::runtime_error("chunk 0");
                                 }
                                 std::this_thread::sleep_for(std::chrono::milliseconds(50));
                                 otherDone = true;
                             }),
                 std::runtime_error);
    EXPECT_TRUE(otherDone.load()) << "the exception reached the caller before the other chunk was done";
    EXPECT_EQ(secondChunksThread(), kept) << "the pool was not freed";
}

// A child of fork() has none of the parent's pool threads: its parallelFor must still finish (not wait for a thread
// that is not there) and visit every index once. The parent's pool exists before the fork.
TEST(Parallel, AChildOfForkStillFinishes)
{
    Visits warm(100);
    parallelFor(100, [&](std::size_t b, std::size_t e) { warm(b, e); });
    ASSERT_TRUE(warm.eachOnce());
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        std::atomic<long> sum{0};
        parallelFor(1000, [&](std::size_t b, std::size_t e) {
            for (std::size_t i = b; i < e; ++i) {
                sum += static_cast<long>(i);
            }
        });
        ::_exit(sum.load() == 499500 ? 0 : 1);
    }
    // A child stuck waiting for the pool never exits: after 20 s (the work takes microseconds) it is killed and the
    // test fails.
    int status = 0;
    pid_t done = 0;
    for (int waited = 0; waited < 2000 && done == 0; ++waited) {
        done = ::waitpid(child, &status, WNOHANG);
        if (done == 0) {
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
        }
    }
    if (done == 0) {
        ::kill(child, SIGKILL);
        ::waitpid(child, &status, 0);
        FAIL() << "the child's parallelFor did not finish in 20 s";
    }
    ASSERT_EQ(done, child);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
}
