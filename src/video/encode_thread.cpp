#include "video/encode_thread.h"

#include <utility>

namespace simplicia::video {

EncodeThread::EncodeThread(Consume consume, std::size_t depth)
    : m_consume(std::move(consume))
    , m_depth(depth > 0 ? depth : 1)
{
    m_thread = std::thread([this] { run(); });
}

EncodeThread::~EncodeThread()
{
    stop(true);
}

EncodeThread::Buffer EncodeThread::buffer()
{
    const std::lock_guard lock(m_mutex);
    if (m_spare.empty()) {
        return {};
    }
    Buffer b = std::move(m_spare.back());
    m_spare.pop_back();
    return b;
}

Expected<void> EncodeThread::push(Buffer filled)
{
    std::unique_lock lock(m_mutex);
    m_changed.wait(lock, [&] { return m_error || m_waiting.size() < m_depth; });
    if (m_error) {
        return std::unexpected(*m_error);
    }
    m_waiting.push_back(std::move(filled));
    m_changed.notify_all();
    return {};
}

Expected<void> EncodeThread::finish()
{
    stop(false);
    const std::lock_guard lock(m_mutex);
    if (m_error) {
        return std::unexpected(*m_error);
    }
    return {};
}

void EncodeThread::stop(bool drop)
{
    {
        const std::lock_guard lock(m_mutex);
        m_closing = true;
        if (drop) {
            m_waiting.clear();
        }
        m_changed.notify_all();
    }
    if (m_thread.joinable()) {
        m_thread.join();
    }
}

void EncodeThread::run()
{
    std::unique_lock lock(m_mutex);
    for (;;) {
        m_changed.wait(lock, [&] { return m_closing || !m_waiting.empty(); });
        if (m_waiting.empty()) {
            return; // closing, and everything handed over is consumed (or dropped)
        }
        Buffer b = std::move(m_waiting.front());
        m_waiting.pop_front();
        m_changed.notify_all(); // room for the producer
        lock.unlock();
        Expected<void> done = m_consume(b);
        lock.lock();
        m_spare.push_back(std::move(b));
        if (!done) {
            m_error = done.error();
            m_waiting.clear();
            m_changed.notify_all(); // a waiting push() sees the error
            return;
        }
    }
}

} // namespace simplicia::video
