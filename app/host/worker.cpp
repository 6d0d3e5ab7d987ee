#include "host/worker.hpp"

#include <cerrno>
#include <ctime>
#include <system_error>

namespace duet::host {

Worker::Worker(std::size_t ring_bytes)
    : requests_(ring_bytes), responses_(ring_bytes),
      request_buffer_(std::make_unique<std::uint8_t[]>(ring_bytes)),
      response_buffer_(std::make_unique<std::uint8_t[]>(ring_bytes)),
      buffer_size_(static_cast<std::uint32_t>(ring_bytes)), schedule_{this, &Worker::schedule} {
    if (sem_init(&wake_, 0, 0) != 0)
        throw std::system_error(errno, std::generic_category(),
                                "cannot create the worker's semaphore");
}

Worker::~Worker() {
    stop();
    sem_destroy(&wake_);
}

void Worker::start(const LV2_Worker_Interface* interface, LV2_Handle handle,
                   std::function<void()> idle, Mode mode) {
    mode_ = mode;
    interface_ = interface != nullptr && interface->work != nullptr ? interface : nullptr;
    handle_ = handle;
    idle_ = std::move(idle);
    thread_ = std::thread([this] { loop(); });
}

void Worker::stop() noexcept {
    if (!thread_.joinable())
        return;
    quit_.store(true, std::memory_order_release);
    sem_post(&wake_);
    thread_.join();
    // Requests may hand the worker what it must free (a plugin's retired buffers): work them.
    work_pending();
}

void Worker::work_pending() noexcept {
    for (;;) {
        const std::int64_t size = requests_.pop(request_buffer_.get(), buffer_size_);
        if (size < 0)
            break;
        if (interface_ == nullptr)
            continue;
        const std::lock_guard lock(work_mutex_);
        interface_->work(handle_, &Worker::respond, this, static_cast<std::uint32_t>(size),
                         request_buffer_.get());
        worked_.fetch_add(1, std::memory_order_release);
    }
}

LV2_Worker_Status Worker::schedule(LV2_Worker_Schedule_Handle handle, std::uint32_t size,
                                   const void* data) {
    auto& worker = *static_cast<Worker*>(handle);
    if (worker.interface_ == nullptr || size > worker.buffer_size_ ||
        !worker.requests_.push(data, size)) {
        worker.refused_.fetch_add(1, std::memory_order_relaxed);
        return LV2_WORKER_ERR_NO_SPACE;
    }
    if (worker.mode_ == Mode::synchronous) {
        worker.work_pending();
        return LV2_WORKER_SUCCESS;
    }
    sem_post(&worker.wake_);
    return LV2_WORKER_SUCCESS;
}

LV2_Worker_Status Worker::respond(LV2_Worker_Respond_Handle handle, std::uint32_t size,
                                  const void* data) {
    auto& worker = *static_cast<Worker*>(handle);
    return worker.responses_.push(data, size) ? LV2_WORKER_SUCCESS : LV2_WORKER_ERR_NO_SPACE;
}

void Worker::loop() {
    while (!quit_.load(std::memory_order_acquire)) {
        timespec deadline{};
        clock_gettime(CLOCK_REALTIME, &deadline);
        deadline.tv_nsec += 20'000'000;
        if (deadline.tv_nsec >= 1'000'000'000) {
            deadline.tv_nsec -= 1'000'000'000;
            ++deadline.tv_sec;
        }
        sem_timedwait(&wake_, &deadline);
        if (mode_ == Mode::threaded) // else schedule_work works each request itself
            work_pending();
        if (idle_) {
            try {
                idle_();
            } catch (...) {
                // The idle task (the log flush) must not end the thread.
            }
        }
    }
}

void Worker::deliver() noexcept {
    if (interface_ == nullptr)
        return;
    for (;;) {
        const std::int64_t size = responses_.pop(response_buffer_.get(), buffer_size_);
        if (size < 0)
            break;
        if (interface_->work_response != nullptr)
            interface_->work_response(handle_, static_cast<std::uint32_t>(size),
                                      response_buffer_.get());
    }
    if (interface_->end_run != nullptr)
        interface_->end_run(handle_);
}

} // namespace duet::host
