// duet::jack::Client against a missing server, a live one and one that shuts down underneath it.
#include "jack/client.hpp"
#include "jack/midi_player.hpp"
#include "jack/midi_recorder.hpp"
#include "support/eventually.hpp"
#include "support/jack_server.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <ctime>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::jack {
namespace {

using ::testing::HasSubstr;

TEST(JackClient, FailsCleanlyWhenTheNamedServerDoesNotExist) {
    const std::string absent = "duet-test-absent-" + std::to_string(getpid());
    try {
        Client client("probe", absent);
        FAIL() << "opened a client on a server that does not exist";
    } catch (const JackError& error) {
        EXPECT_THAT(error.what(), HasSubstr("'probe'"));
        EXPECT_THAT(error.what(), HasSubstr("'" + absent + "'"));
        EXPECT_THAT(error.what(), HasSubstr("no server is running under that name"));
    }
}

TEST(JackClient, RefusesToConnectAPortThatDoesNotExist) {
    test::JackServer server;
    MidiRecorder recorder(16, server.client_name("recorder"), server.name());
    try {
        recorder.client().connect("nobody:midi_out", recorder.port_name());
        FAIL() << "connected a port that does not exist";
    } catch (const JackError& error) {
        EXPECT_THAT(error.what(), HasSubstr("no port named 'nobody:midi_out'"));
    }
}

TEST(JackClient, ConnectsPortsAndSeesTheConnection) {
    test::JackServer server;
    MidiPlayer player({}, server.client_name("player"), server.name());
    MidiRecorder first(16, server.client_name("first"), server.name());
    MidiRecorder second(16, server.client_name("second"), server.name());
    Client& patchbay = player.client();
    EXPECT_FALSE(patchbay.connected(player.port_name(), first.port_name()));
    patchbay.connect(player.port_name(), first.port_name());
    patchbay.connect(player.port_name(), first.port_name()); // already there: still fine
    EXPECT_TRUE(test::eventually(
        [&] { return patchbay.connected(player.port_name(), first.port_name()); }));
    EXPECT_FALSE(patchbay.connected(player.port_name(), second.port_name()));
}

TEST(JackClient, MarksItselfDeadWhenTheServerShutsDown) {
    test::JackServer server;
    MidiRecorder recorder(16, server.client_name("recorder"), server.name());
    ASSERT_TRUE(recorder.client().alive());
    EXPECT_EQ(recorder.client().shutdown_reason(), "");
    server.stop();
    ASSERT_TRUE(test::eventually([&] { return !recorder.client().alive(); }));
    EXPECT_THROW(recorder.client().frame_time(), JackError);
    EXPECT_THROW(recorder.client().connect("a:b", "c:d"), JackError);
    // Leaving the scope closes the dead client and deactivates the recorder without a server.
}

// A handler that, in one chosen period, works for two periods' worth of CPU time, and in another
// sleeps a millisecond (gives up the CPU on its own); the other periods do nothing.
class WorkAndSleep final : public ProcessHandler {
public:
    explicit WorkAndSleep(double period_s) : period_s_(period_s) {}
    void process(jack_nframes_t) noexcept override {
        const std::uint64_t call = calls_.load(std::memory_order_relaxed) + 1;
        if (call == kWorkCall) {
            timespec began{}, now{};
            clock_gettime(CLOCK_THREAD_CPUTIME_ID, &began);
            do
                clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
            while ((now.tv_sec - began.tv_sec) + (now.tv_nsec - began.tv_nsec) * 1e-9 <
                   2.0 * period_s_);
        } else if (call == kSleepCall) {
            usleep(1000);
        }
        calls_.store(call, std::memory_order_release);
    }
    std::uint64_t calls() const { return calls_.load(std::memory_order_acquire); }
    static constexpr std::uint64_t kWorkCall = 20;
    static constexpr std::uint64_t kSleepCall = 40;

private:
    double period_s_;
    std::atomic<std::uint64_t> calls_{0};
};

TEST(JackClient, TimesItsCallbacksWorkApartFromWaiting) {
    test::JackServer server;
    Client client(server.client_name("timed"), server.name());
    const double period = static_cast<double>(client.buffer_size()) / client.sample_rate();
    WorkAndSleep handler(period);
    const double before =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    client.activate(handler);
    ASSERT_TRUE(test::eventually([&] { return handler.calls() > WorkAndSleep::kSleepCall + 10; }));
    client.deactivate();
    const double after =
        std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    const ProcessTiming timing = client.process_timing();
    EXPECT_GE(timing.calls, WorkAndSleep::kSleepCall + 10);
    // The working callback overran its period by its own CPU time, and so by the wall clock.
    EXPECT_GE(timing.work.over_period, 1u);
    EXPECT_GE(timing.work.longest, 2.0 * period);
    EXPECT_GE(timing.wall.over_period, 1u);
    EXPECT_GE(timing.wall.longest, 2.0 * period);
    // The sleeping one gave up the CPU on its own, but a millisecond is within its period: only
    // the working one was late by itself.
    EXPECT_GE(timing.blocked, 1u);
    EXPECT_GE(timing.late_by_itself, 1u);
    EXPECT_LE(timing.late_by_itself, timing.wall.over_period);
    // Each is kept with its time (on the steady clock, within the test) and its two lengths: the
    // working one among them, two periods of work.
    ASSERT_EQ(timing.latest_late.size(),
              std::min<std::size_t>(timing.late_by_itself, Client::kLateKept));
    bool working_one = false;
    for (const LateCallback& late : timing.latest_late) {
        EXPECT_GT(late.began, before);
        EXPECT_LT(late.began + late.wall, after);
        EXPECT_LE(late.work, late.wall + 1e-4);
        working_one = working_one || late.work >= 2.0 * period;
    }
    EXPECT_TRUE(working_one);
    // Working two periods, the client was still in its callback when the next cycles began: it
    // skipped them, and each skip kept is whole periods, noticed within the test.
    EXPECT_GE(timing.skips, 1u);
    ASSERT_EQ(timing.latest_skips.size(), std::min<std::size_t>(timing.skips, Client::kSkipsKept));
    std::uint64_t frames = 0;
    for (const SkippedCycles& skip : timing.latest_skips) {
        EXPECT_GE(skip.frames, client.buffer_size());
        EXPECT_EQ(skip.frames % client.buffer_size(), 0u);
        EXPECT_GT(skip.noticed, before);
        EXPECT_LT(skip.noticed, after);
        frames += skip.frames;
    }
    EXPECT_EQ(frames, timing.frames_skipped);
    // The rest did nothing: over 50 and more calls the mean work is about 2/50 of a period; and
    // each callback's CPU time lies within its wall time.
    EXPECT_LT(timing.work.mean, 0.2 * period);
    EXPECT_LE(timing.work.mean, timing.wall.mean);
}

} // namespace
} // namespace duet::jack
