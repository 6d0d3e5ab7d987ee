#include "host/plugin_log.hpp"

#include <array>
#include <cstdio>
#include <cstring>
#include <iostream>

namespace duet::host {
namespace {

thread_local bool on_audio_thread = false;

void print_to_stderr(std::string_view plugin, std::string_view level, std::string_view text) {
    std::cerr << plugin << ": " << level << ": " << text << '\n';
}

} // namespace

PluginLog::AudioThreadScope::AudioThreadScope() noexcept : previous_(on_audio_thread) {
    on_audio_thread = true;
}

PluginLog::AudioThreadScope::~AudioThreadScope() {
    on_audio_thread = previous_;
}

PluginLog::PluginLog(std::string plugin_name, UridMap& urids, LogSink sink)
    : plugin_name_(std::move(plugin_name)),
      sink_(sink ? std::move(sink) : LogSink(print_to_stderr)), error_(urids.map(LV2_LOG__Error)),
      warning_(urids.map(LV2_LOG__Warning)), note_(urids.map(LV2_LOG__Note)),
      trace_(urids.map(LV2_LOG__Trace)), log_{this, &PluginLog::log_printf,
                                              &PluginLog::log_vprintf} {}

int PluginLog::log_printf(LV2_Log_Handle handle, LV2_URID type, const char* format, ...) {
    va_list args;
    va_start(args, format);
    const int written = static_cast<PluginLog*>(handle)->vprintf(type, format, args);
    va_end(args);
    return written;
}

int PluginLog::log_vprintf(LV2_Log_Handle handle, LV2_URID type, const char* format, va_list args) {
    return static_cast<PluginLog*>(handle)->vprintf(type, format, args);
}

std::string_view PluginLog::level(LV2_URID type) const noexcept {
    if (type == error_)
        return "error";
    if (type == warning_)
        return "warning";
    if (type == trace_)
        return "trace";
    return "note";
}

int PluginLog::vprintf(LV2_URID type, const char* format, va_list args) noexcept {
    if (format == nullptr)
        return 0;
    // The message after the type's URID, formatted on the stack.
    std::array<char, sizeof(LV2_URID) + 512> message{};
    const int length = std::vsnprintf(message.data() + sizeof(LV2_URID), 512, format, args);
    if (length < 0)
        return length;
    std::size_t text_length = std::strlen(message.data() + sizeof(LV2_URID));
    while (text_length > 0 && message[sizeof(LV2_URID) + text_length - 1] == '\n')
        --text_length;
    if (on_audio_thread) {
        std::memcpy(message.data(), &type, sizeof type);
        if (!ring_.push(message.data(), static_cast<std::uint32_t>(sizeof(LV2_URID) + text_length)))
            dropped_.fetch_add(1, std::memory_order_relaxed);
        return length;
    }
    try {
        deliver(type, std::string_view(message.data() + sizeof(LV2_URID), text_length));
    } catch (...) {
        // A sink that fails must not take the plugin down with it.
    }
    return length;
}

void PluginLog::deliver(LV2_URID type, std::string_view text) {
    const std::lock_guard lock(deliver_mutex_);
    sink_(plugin_name_, level(type), text);
}

void PluginLog::flush() {
    const std::lock_guard one_consumer(flush_mutex_);
    std::array<char, sizeof(LV2_URID) + 512> message{};
    for (;;) {
        const std::int64_t size = ring_.pop(message.data(), message.size());
        if (size < 0)
            return;
        if (size < static_cast<std::int64_t>(sizeof(LV2_URID)) ||
            size > static_cast<std::int64_t>(message.size()))
            continue;
        LV2_URID type = 0;
        std::memcpy(&type, message.data(), sizeof type);
        deliver(type, std::string_view(message.data() + sizeof type,
                                       static_cast<std::size_t>(size) - sizeof type));
    }
}

} // namespace duet::host
