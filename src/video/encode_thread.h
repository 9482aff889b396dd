#pragma once
// A video encoder's second thread (docs/video.md, "Rendering and encoding overlap"): the caller converts a frame
// to 8-bit and hands it over; the consumer (colour conversion, the codec, the muxer) runs on this thread while the
// caller renders the next frame. At most `depth` frames wait between them, so memory stays a few frames whatever
// the clip's length; the buffers are recycled.
#include "core/expected.h"

#include <condition_variable>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

namespace simplicia::video {

class EncodeThread {
public:
    using Buffer = std::vector<std::uint8_t>;
    /// Called on the thread, once per buffer, in the order they were handed over.
    using Consume = std::function<Expected<void>(const Buffer&)>;

    EncodeThread(Consume consume, std::size_t depth);
    /// Drops what still waits (the consumer finishes the buffer it has) and joins the thread.
    ~EncodeThread();
    EncodeThread(const EncodeThread&) = delete;
    EncodeThread& operator=(const EncodeThread&) = delete;

    /// A buffer to fill: one the consumer is done with, or a new one.
    Buffer buffer();
    /// Hands a filled buffer over, waiting while `depth` buffers wait. Once the consumer has failed, its first
    /// error (and the buffer is dropped); the consumer is not called again after a failure.
    Expected<void> push(Buffer filled);
    /// Waits until every buffer handed over is consumed and stops the thread: the consumer's first error, if any.
    /// Nothing may be pushed afterwards.
    Expected<void> finish();

private:
    void run();
    void stop(bool drop);

    Consume m_consume;
    std::size_t m_depth;
    std::mutex m_mutex;
    std::condition_variable m_changed;
    std::deque<Buffer> m_waiting;
    std::vector<Buffer> m_spare;
    std::optional<Error> m_error;
    bool m_closing = false;
    std::thread m_thread;
};

} // namespace simplicia::video
