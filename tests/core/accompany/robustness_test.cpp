// Bad input: floods, stray note-offs, stuck keys, garbage bytes. Nothing crashes, the chord
// stream stays well formed (every note-on has one note-off) and the real-time path allocates
// nothing.
#include "accompany/engine.hpp"
#include "allocation/allocation_counter.hpp"
#include "model/lstm_chord_model.hpp"
#include "performance.hpp"

#include <array>
#include <filesystem>
#include <random>

#include <gtest/gtest.h>

namespace duet::accompany {
namespace {

using test::kRate;

void expect_well_formed(const std::vector<test::TimedEvent>& stream, bool all_released) {
    std::array<int, 128> sounding{};
    std::int64_t last = 0;
    for (const auto& e : stream) {
        EXPECT_GE(e.frame, last);
        last = e.frame;
        if (e.on()) {
            ASSERT_EQ(sounding[e.key], 0);
            sounding[e.key] = 1;
        } else {
            ASSERT_EQ(sounding[e.key], 1);
            sounding[e.key] = 0;
        }
    }
    if (all_released) {
        for (int s : sounding)
            EXPECT_EQ(s, 0);
    }
}

/// Random MIDI bytes of every kind at `per_second` events a second for `seconds`.
std::vector<test::TimedEvent> flood(double per_second, double seconds, std::uint32_t seed) {
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> byte(0, 255);
    std::vector<test::TimedEvent> events;
    const auto n = static_cast<int>(per_second * seconds);
    for (int i = 0; i < n; ++i) {
        const auto frame = static_cast<std::int64_t>(i * kRate / per_second);
        const int kind = byte(rng) % 4;
        const auto status = static_cast<std::uint8_t>(kind == 0   ? byte(rng)
                                                      : kind == 1 ? 0x80 | (byte(rng) & 15)
                                                                  : 0x90 | (byte(rng) & 15));
        events.push_back({frame, status, static_cast<std::uint8_t>(byte(rng)),
                          static_cast<std::uint8_t>(byte(rng))});
    }
    return events;
}

TEST(Robustness, AFloodOfTenThousandEventsASecond) {
    Settings s;
    s.model = ModelChoice::template_baseline;
    Engine engine(kRate, s, nullptr);
    // Random note-ons without note-offs are stuck keys: the phrase outlives them by at most 8
    // phrase lengths at the slowest tempo (30 BPM: 128 s).
    const auto run = test::perform(engine, flood(10000, 6.0, 3), std::llround(300 * kRate), 256);
    EXPECT_TRUE(engine.idle());
    expect_well_formed(run.chords, true);
    expect_well_formed(run.cues, true);
    EXPECT_FALSE(run.reports.empty()); // it kept playing through the flood
}

TEST(Robustness, StrayNoteOffsAndStuckKeys) {
    std::vector<test::TimedEvent> input;
    input.push_back({1000, 0x80, 60, 0});    // a note-off with no note-on: ignored
    input.push_back({2000, 0x90, 60, 0});    // velocity 0 note-on = note-off, also stray
    input.push_back({48000, 0x90, 64, 100}); // a key pressed and never released
    input.push_back({48000, 0x90, 64, 100}); // struck again while down
    Settings s;
    s.model = ModelChoice::template_baseline;
    s.phrase_end_bars = 1;
    Engine engine(kRate, s, nullptr);
    const auto run = test::perform(engine, input, std::llround(120 * kRate), 256);
    expect_well_formed(run.chords, true);
    // The stuck key keeps the phrase alive, but not for ever: it ends, releasing everything.
    EXPECT_EQ(run.status.back().bar, 0);
    EXPECT_FALSE(run.chords.empty());
}

TEST(Robustness, SilenceAndEmptyPeriodsProduceNothing) {
    Engine engine(kRate, Settings{}, nullptr);
    const auto run = test::perform(engine, {}, std::llround(10 * kRate));
    EXPECT_TRUE(run.chords.empty());
    EXPECT_TRUE(run.reports.empty());
    engine.process(0, {}); // a zero-length period is fine
    EXPECT_EQ(engine.status().bar, 0);
}

TEST(Robustness, TheRealTimePathAllocatesNothing) {
    std::unique_ptr<model::LstmChordModel> lstm;
    const std::filesystem::path model_file =
        std::filesystem::path(DUET_SOURCE_DIR) / "resources/models/chord-lstm.duetlstm";
    lstm = std::make_unique<model::LstmChordModel>(model::LstmChordModel::load(model_file));
    Settings s;
    s.lead = 0.08;
    s.decision = DecisionMode::anticipate;
    s.key.reset();            // key estimation on the real-time path too
    s.downbeat_window = 0.03; // listening (the default) with a wait at the downbeat
    Engine engine(kRate, s, lstm.get());

    auto notes = test::quarter_notes(
        {60, 64, 67, 72, 62, 65, 69, 72, 67, 71, 74, 79, 60, 64, 67, 72}, 110.0, 0.3);
    const auto melody = test::note_events(notes, kRate);
    auto noise = flood(10000, 2.0, 9); // after the melody, from 10 s on
    for (auto& e : noise)
        e.frame += 48000 * 10;
    std::vector<midi::MidiEvent> block;
    block.reserve(4096);
    std::size_t next_melody = 0, next_noise = 0;
    std::size_t chord_events = 0;
    Settings changed = s;
    changed.octave = 4;

    const duet::test::CountAllocations counter;
    for (int period = 0; period < 48000 * 14 / 64; ++period) {
        const std::int64_t start = engine.now();
        block.clear();
        auto take = [&](const std::vector<test::TimedEvent>& src, std::size_t& next) {
            while (next < src.size() && src[next].frame < start + 64) {
                midi::MidiEvent m;
                m.frame =
                    static_cast<std::uint32_t>(std::max<std::int64_t>(src[next].frame - start, 0));
                m.size = 3;
                m.bytes = {src[next].status, src[next].key, src[next].velocity};
                block.push_back(m);
                ++next;
            }
        };
        take(melody, next_melody);
        take(noise, next_noise);
        if (period == 3000)
            engine.set_settings(changed);
        engine.process(64, block);
        chord_events += engine.chords().size();
        (void)engine.status();
        while (engine.reports().try_pop()) {
        }
    }
    engine.panic();
    engine.process(64, {});
    EXPECT_EQ(counter.count(), 0u);
    EXPECT_GT(chord_events, 0u);
}

} // namespace
} // namespace duet::accompany
