#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <stdexcept>

namespace duet::host {

/// A bounded lock-free ring of variable-sized byte messages for exactly one producer thread and
/// one consumer thread (the worker's requests and responses). Storage is allocated by the
/// constructor; push and pop never allocate, lock or throw. Each message is stored as its size
/// (4 bytes) followed by its bytes, wrapping around the end of the storage.
class ByteRing {
public:
    /// A ring of `capacity` bytes of storage (message sizes included). Throws
    /// std::invalid_argument when it is less than 8.
    explicit ByteRing(std::size_t capacity)
        : capacity_(checked(capacity)), bytes_(std::make_unique<std::uint8_t[]>(capacity)) {}

    ByteRing(const ByteRing&) = delete;
    ByteRing& operator=(const ByteRing&) = delete;

    /// Producer: appends a message of `size` bytes; false, leaving the ring unchanged, when it
    /// does not fit.
    bool push(const void* data, std::uint32_t size) noexcept {
        const std::uint64_t tail = tail_.load(std::memory_order_relaxed);
        const std::uint64_t head = head_.load(std::memory_order_acquire);
        const std::uint64_t needed = sizeof(std::uint32_t) + std::uint64_t{size};
        if (capacity_ - (tail - head) < needed)
            return false;
        write(tail, &size, sizeof size);
        write(tail + sizeof size, data, size);
        tail_.store(tail + needed, std::memory_order_release);
        return true;
    }

    /// Consumer: the size of the oldest message, or -1 when the ring is empty.
    std::int64_t next_size() const noexcept {
        const std::uint64_t head = head_.load(std::memory_order_relaxed);
        if (tail_.load(std::memory_order_acquire) == head)
            return -1;
        std::uint32_t size = 0;
        read(head, &size, sizeof size);
        return size;
    }

    /// Consumer: removes the oldest message into `data` (room for `room` bytes) and returns its
    /// size; -1 when the ring is empty. A message longer than `room` is dropped and its size
    /// returned, with nothing copied.
    std::int64_t pop(void* data, std::uint32_t room) noexcept {
        const std::int64_t size = next_size();
        if (size < 0)
            return -1;
        const std::uint64_t head = head_.load(std::memory_order_relaxed);
        if (static_cast<std::uint64_t>(size) <= room)
            read(head + sizeof(std::uint32_t), data, static_cast<std::size_t>(size));
        head_.store(head + sizeof(std::uint32_t) + static_cast<std::uint64_t>(size),
                    std::memory_order_release);
        return size;
    }

    std::size_t capacity() const noexcept { return capacity_; }
    /// Whether no message is waiting; either side may ask (the answer may be stale at once).
    bool empty() const noexcept {
        return head_.load(std::memory_order_acquire) == tail_.load(std::memory_order_acquire);
    }

private:
    static std::size_t checked(std::size_t capacity) {
        if (capacity < 8)
            throw std::invalid_argument("ByteRing: capacity must be at least 8 bytes");
        return capacity;
    }

    void write(std::uint64_t at, const void* data, std::size_t size) noexcept {
        if (size == 0)
            return;
        const std::size_t start = static_cast<std::size_t>(at % capacity_);
        const std::size_t first = size < capacity_ - start ? size : capacity_ - start;
        std::memcpy(bytes_.get() + start, data, first);
        std::memcpy(bytes_.get(), static_cast<const std::uint8_t*>(data) + first, size - first);
    }

    void read(std::uint64_t at, void* data, std::size_t size) const noexcept {
        if (size == 0)
            return;
        const std::size_t start = static_cast<std::size_t>(at % capacity_);
        const std::size_t first = size < capacity_ - start ? size : capacity_ - start;
        std::memcpy(data, bytes_.get() + start, first);
        std::memcpy(static_cast<std::uint8_t*>(data) + first, bytes_.get(), size - first);
    }

    const std::size_t capacity_;
    const std::unique_ptr<std::uint8_t[]> bytes_;
    alignas(64) std::atomic<std::uint64_t> head_{0}; // written by the consumer
    alignas(64) std::atomic<std::uint64_t> tail_{0}; // written by the producer
};

} // namespace duet::host
