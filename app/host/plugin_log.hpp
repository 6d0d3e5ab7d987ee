#pragma once

#include "host/byte_ring.hpp"
#include "host/urid_map.hpp"

#include <atomic>
#include <cstdarg>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <string_view>

#include <lv2/log/log.h>

namespace duet::host {

/// Where a plugin's log messages go: the plugin's name, the level ("error", "warning", "note",
/// "trace") and the text without a trailing newline. Called on a non-real-time thread.
using LogSink =
    std::function<void(std::string_view plugin, std::string_view level, std::string_view text)>;

/// The log:log feature of one plugin instance. By default it writes "<plugin name>: <level>:
/// <text>" lines to stderr.
///
/// LV2 lets a plugin log from run(). Messages logged on the instance's audio thread (marked by
/// AudioThreadScope) are formatted with vsnprintf into a fixed stack buffer (at most 511 bytes,
/// longer ones are cut) and queued in a preallocated lock-free ring; flush(), called by the
/// instance's worker thread, hands them to the sink. So a plugin's log call on the audio thread
/// neither locks nor does I/O; vsnprintf does not allocate for the ordinary conversions (glibc may
/// for wide-character strings). When the ring is full the message is dropped and counted.
/// Messages from other threads go to the sink at once, one at a time.
class PluginLog {
public:
    PluginLog(std::string plugin_name, UridMap& urids, LogSink sink = {});
    PluginLog(const PluginLog&) = delete;
    PluginLog& operator=(const PluginLog&) = delete;

    LV2_Log_Log* feature() { return &log_; }

    /// Hands the messages queued by the audio thread to the sink. Any non-real-time thread (the
    /// worker's idle task, an owner that outruns it): one at a time takes from the ring.
    void flush();
    /// Audio-thread messages lost because the ring was full.
    std::size_t dropped() const { return dropped_.load(std::memory_order_relaxed); }

    /// Marks the current thread as this process's audio thread while it lives.
    class AudioThreadScope {
    public:
        AudioThreadScope() noexcept;
        ~AudioThreadScope();
        AudioThreadScope(const AudioThreadScope&) = delete;
        AudioThreadScope& operator=(const AudioThreadScope&) = delete;

    private:
        bool previous_;
    };

private:
    static int log_printf(LV2_Log_Handle handle, LV2_URID type, const char* format, ...);
    static int log_vprintf(LV2_Log_Handle handle, LV2_URID type, const char* format, va_list args);
    int vprintf(LV2_URID type, const char* format, va_list args) noexcept;
    std::string_view level(LV2_URID type) const noexcept;
    void deliver(LV2_URID type, std::string_view text);

    std::string plugin_name_;
    LogSink sink_;
    LV2_URID error_, warning_, note_, trace_;
    LV2_Log_Log log_{};
    ByteRing ring_{16384}; ///< audio thread → flush(): the type's URID, then the text
    std::atomic<std::size_t> dropped_{0};
    std::mutex deliver_mutex_; ///< one message at a time into the sink (non-real-time threads)
    std::mutex flush_mutex_;   ///< one flush() at a time: the ring has one consumer
};

} // namespace duet::host
