#pragma once

#include "host/byte_ring.hpp"

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>

#include <lv2/core/lv2.h>
#include <lv2/worker/worker.h>
#include <semaphore.h>

namespace duet::host {

/// The worker extension for one instance, and that instance's non-real-time helper thread.
///
/// schedule_work (the work:schedule feature) may be called from run() only: it copies the request
/// into a lock-free ring and posts a semaphore (sem_post is async-signal-safe and does not lock).
/// The worker thread takes requests in order and calls the plugin's work() under work_mutex(),
/// whose responses go into a second ring; the audio thread calls deliver() right after run(),
/// which hands each response to work_response() and then calls end_run(), as the worker spec
/// asks (responses are delivered in the same context as run, after it).
///
/// The thread also wakes every 20 ms to run the idle task (the log flush), so it runs even for a
/// plugin without a worker interface.
///
/// Run faster than real time (an offline render), the worker is synchronous, as LV2 hosts make it
/// when they free-wheel: schedule_work calls work() at once on the caller's thread, and the
/// responses still wait for deliver() after run(), so a render comes out the same every time.
class Worker {
public:
    /// A worker with rings of `ring_bytes` each. Call start() once the instance exists.
    explicit Worker(std::size_t ring_bytes = 65536);
    ~Worker();
    Worker(const Worker&) = delete;
    Worker& operator=(const Worker&) = delete;

    /// The work:schedule feature, for instantiate.
    LV2_Worker_Schedule* feature() { return &schedule_; }

    /// Who calls the plugin's work().
    enum class Mode {
        threaded,    ///< the worker thread, off the audio thread (live)
        synchronous, ///< schedule_work itself, on the thread that runs the plugin (offline)
    };
    /// Starts the thread: `interface` (null when the plugin has none) on `handle`, and `idle`
    /// run on every wake-up.
    void start(const LV2_Worker_Interface* interface, LV2_Handle handle, std::function<void()> idle,
               Mode mode = Mode::threaded);
    /// Stops and joins the thread (the destructor does it too), then works the requests still
    /// waiting on the caller's thread. Their responses wait for deliver().
    void stop() noexcept;

    /// Audio thread, after run(): delivers the responses and calls end_run.
    void deliver() noexcept;

    /// Held by the worker thread around each work() call. A host thread that must not run
    /// concurrently with work() (state restore) takes it too.
    std::mutex& work_mutex() { return work_mutex_; }

    /// Requests refused because the request ring was full (or there is no worker interface).
    std::size_t refused() const { return refused_.load(std::memory_order_relaxed); }
    /// Requests worked so far.
    std::size_t worked() const { return worked_.load(std::memory_order_acquire); }

private:
    static LV2_Worker_Status schedule(LV2_Worker_Schedule_Handle handle, std::uint32_t size,
                                      const void* data);
    static LV2_Worker_Status respond(LV2_Worker_Respond_Handle handle, std::uint32_t size,
                                     const void* data);
    void loop();
    /// Works every waiting request, in order.
    void work_pending() noexcept;

    ByteRing requests_;
    ByteRing responses_;
    std::unique_ptr<std::uint8_t[]> request_buffer_;  ///< worker thread's
    std::unique_ptr<std::uint8_t[]> response_buffer_; ///< audio thread's
    std::uint32_t buffer_size_;
    const LV2_Worker_Interface* interface_ = nullptr;
    LV2_Handle handle_ = nullptr;
    std::function<void()> idle_;
    Mode mode_ = Mode::threaded;
    LV2_Worker_Schedule schedule_{};
    sem_t wake_{};
    std::atomic<bool> quit_{false};
    std::atomic<std::size_t> refused_{0};
    std::atomic<std::size_t> worked_{0};
    std::mutex work_mutex_;
    std::thread thread_;
};

} // namespace duet::host
