// duet::host::PluginLog: messages from other threads go to the sink at once; messages from the
// audio thread wait in the ring for flush().
#include "host/plugin_log.hpp"

#include <atomic>
#include <chrono>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace duet::host {
namespace {

struct Line {
    std::string plugin, level, text;
    friend bool operator==(const Line&, const Line&) = default;
};

class PluginLogTest : public ::testing::Test {
protected:
    UridMap urids;
    std::vector<Line> lines;
    PluginLog log{"Duet Test", urids,
                  [this](std::string_view plugin, std::string_view level, std::string_view text) {
                      lines.push_back({std::string(plugin), std::string(level), std::string(text)});
                  }};

    void say(const char* type, const char* format, int value) {
        LV2_Log_Log* feature = log.feature();
        feature->printf(feature->handle, urids.map(type), format, value);
    }
};

TEST_F(PluginLogTest, WritesAMessageFromAnOrdinaryThreadAtOnce) {
    say(LV2_LOG__Error, "model file missing (%d)\n", 7);
    say(LV2_LOG__Warning, "careful %d", 1);
    say(LV2_LOG__Trace, "trace %d", 2);
    say(LV2_LOG__Note, "note %d", 3);
    EXPECT_EQ(lines, (std::vector<Line>{{"Duet Test", "error", "model file missing (7)"},
                                        {"Duet Test", "warning", "careful 1"},
                                        {"Duet Test", "trace", "trace 2"},
                                        {"Duet Test", "note", "note 3"}}));
}

TEST_F(PluginLogTest, KeepsAudioThreadMessagesUntilFlushed) {
    {
        const PluginLog::AudioThreadScope audio_thread;
        say(LV2_LOG__Warning, "late by %d frames", 12);
        say(LV2_LOG__Error, "dropped %d", 3);
    }
    EXPECT_TRUE(lines.empty());
    log.flush();
    EXPECT_EQ(lines, (std::vector<Line>{{"Duet Test", "warning", "late by 12 frames"},
                                        {"Duet Test", "error", "dropped 3"}}));
    EXPECT_EQ(log.dropped(), 0u);
}

TEST_F(PluginLogTest, CountsAudioThreadMessagesThatDoNotFit) {
    {
        const PluginLog::AudioThreadScope audio_thread;
        for (int i = 0; i < 2000; ++i)
            say(LV2_LOG__Note, "message number %d, long enough to fill the ring sooner", i);
    }
    log.flush();
    EXPECT_GT(log.dropped(), 0u);
    EXPECT_EQ(lines.size() + log.dropped(), 2000u);
    EXPECT_EQ(lines.front().text, "message number 0, long enough to fill the ring sooner");
}

} // namespace
} // namespace duet::host

namespace duet::host {
namespace {

// The worker's idle task and an owner that outruns it may flush at once: each message still
// reaches the sink once, in order, while the audio thread keeps writing.
TEST(PluginLogFlush, TwoThreadsFlushingDeliverEachMessageOnceInOrder) {
    UridMap urids;
    std::vector<int> received;
    std::mutex received_mutex;
    PluginLog log{"Duet Test", urids,
                  [&](std::string_view, std::string_view, std::string_view text) {
                      const std::lock_guard lock(received_mutex);
                      received.push_back(std::stoi(std::string(text)));
                  }};
    constexpr int kBatches = 40;
    constexpr int kBatch = 500; // fits the ring: nothing is dropped while the flushers keep up
    constexpr int kMessages = kBatches * kBatch;
    const auto count = [&] {
        const std::lock_guard lock(received_mutex);
        return received.size();
    };
    std::atomic<bool> written{false};
    std::thread audio([&] {
        const PluginLog::AudioThreadScope audio_thread;
        LV2_Log_Log* feature = log.feature();
        const LV2_URID note = urids.map(LV2_LOG__Note);
        for (int batch = 0; batch < kBatches; ++batch) {
            for (int i = batch * kBatch; i < (batch + 1) * kBatch; ++i)
                feature->printf(feature->handle, note, "%d", i);
            // Bounded: the flushers spin; 10 s is far beyond what they take.
            const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
            while (count() < static_cast<std::size_t>((batch + 1) * kBatch) &&
                   std::chrono::steady_clock::now() < deadline)
                std::this_thread::yield();
        }
        written = true;
    });
    const auto flusher = [&] {
        while (!written)
            log.flush();
        log.flush();
    };
    std::thread a(flusher), b(flusher);
    audio.join();
    a.join();
    b.join();
    EXPECT_EQ(log.dropped(), 0u);
    ASSERT_EQ(received.size(), static_cast<std::size_t>(kMessages));
    for (int i = 0; i < kMessages; ++i)
        ASSERT_EQ(received[static_cast<std::size_t>(i)], i);
}

} // namespace
} // namespace duet::host
