// The encoder's second thread (video/encode_thread.h): order, bounded waiting, the consumer's first error, and
// stopping with frames still waiting.
#include "video/encode_thread.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

namespace simplicia::video {
namespace {

EncodeThread::Buffer numbered(EncodeThread& thread, std::uint8_t n)
{
    EncodeThread::Buffer b = thread.buffer();
    b.assign(3, n);
    return b;
}

TEST(EncodeThread, ConsumesEveryBufferInOrderAndRecyclesThem)
{
    std::vector<int> seen;
    std::size_t largestCapacity = 0;
    EncodeThread thread(
        [&](const EncodeThread::Buffer& b) {
            seen.push_back(b.at(0));
            largestCapacity = std::max(largestCapacity, b.capacity());
            return Expected<void>{};
        },
        1);
    int recycled = 0;
    for (int k = 0; k < 50; ++k) {
        EncodeThread::Buffer b = thread.buffer();
        recycled += b.capacity() > 0 ? 1 : 0;
        b.assign(3, static_cast<std::uint8_t>(k));
        ASSERT_TRUE(thread.push(std::move(b)).has_value());
    }
    ASSERT_TRUE(thread.finish().has_value());
    ASSERT_EQ(seen.size(), 50u);
    for (int k = 0; k < 50; ++k) {
        EXPECT_EQ(seen[static_cast<std::size_t>(k)], k);
    }
    // At most depth + 2 buffers are ever alive (one filled, one waiting, one consumed): the rest are recycled.
    EXPECT_GE(recycled, 47);
}

TEST(EncodeThread, TheProducerWaitsWhileDepthBuffersWait)
{
    std::atomic<bool> release{false};
    std::atomic<int> consumed{0};
    EncodeThread thread(
        [&](const EncodeThread::Buffer&) {
            while (!release.load()) {
                std::this_thread::sleep_for(std::chrono::milliseconds(1));
            }
            ++consumed;
            return Expected<void>{};
        },
        2);
    std::atomic<int> pushed{0};
    std::thread producer([&] {
        for (int k = 0; k < 6; ++k) {
            ASSERT_TRUE(thread.push(numbered(thread, static_cast<std::uint8_t>(k))).has_value());
            ++pushed;
        }
    });
    // The consumer holds one buffer and two wait: the fourth push blocks until the consumer moves on.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (pushed.load() < 3 && std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    EXPECT_EQ(pushed.load(), 3);
    EXPECT_EQ(consumed.load(), 0);
    release = true;
    producer.join();
    ASSERT_TRUE(thread.finish().has_value());
    EXPECT_EQ(consumed.load(), 6);
}

TEST(EncodeThread, TheFirstErrorStopsTheConsumerAndReachesTheProducer)
{
    std::vector<int> seen;
    EncodeThread thread(
        [&](const EncodeThread::Buffer& b) -> Expected<void> {
            seen.push_back(b.at(0));
            if (b.at(0) == 3) {
                return fail("disk full at frame 3");
            }
            return {};
        },
        1);
    bool refused = false;
    for (int k = 0; k < 20 && !refused; ++k) {
        auto pushed = thread.push(numbered(thread, static_cast<std::uint8_t>(k)));
        if (!pushed) {
            EXPECT_EQ(pushed.error().message, "disk full at frame 3");
            refused = true;
        }
    }
    // The error is seen by a later push (the thread may still be on frame 3 when 4 and 5 are pushed).
    auto finished = thread.finish();
    ASSERT_FALSE(finished.has_value());
    EXPECT_EQ(finished.error().message, "disk full at frame 3");
    EXPECT_EQ(seen, (std::vector<int>{0, 1, 2, 3})) << "nothing is consumed after the failure";
    EXPECT_TRUE(refused) << "a push after the failure reports it";
}

TEST(EncodeThread, DestroyingItDropsWhatWaitsAndJoins)
{
    std::atomic<int> consumed{0};
    std::atomic<bool> started{false};
    {
        EncodeThread thread(
            [&](const EncodeThread::Buffer&) {
                started = true;
                std::this_thread::sleep_for(std::chrono::milliseconds(20));
                ++consumed;
                return Expected<void>{};
            },
            1);
        ASSERT_TRUE(thread.push(numbered(thread, 0)).has_value());
        ASSERT_TRUE(thread.push(numbered(thread, 1)).has_value());
        while (!started.load()) {
            std::this_thread::sleep_for(std::chrono::milliseconds(1));
        }
    }
    // The buffer in the consumer's hands is finished; the one still waiting may or may not have been taken.
    EXPECT_GE(consumed.load(), 1);
    EXPECT_LE(consumed.load(), 2);
}

} // namespace
} // namespace simplicia::video
