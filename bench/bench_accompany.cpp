// The accompaniment engine's cost per JACK period (64 frames at 48 kHz: a 1333 µs budget) with the
// shipped LSTM: every period of a 16-bar performance on average, and the worst kind of period, the
// one holding a bar line (the last token pushed, the decision, the stroke scheduled). Times are
// measured per period with a steady clock (manual time), the performance restarting as needed.
// And the worst periods of a whole rehearsal as the soak plays it (./run soak), by the thread's
// CPU clock, the clock the soak's "work" is measured by.
#include "accompany/engine.hpp"
#include "accompany/humanize.hpp"
#include "accompany/offline.hpp"
#include "midi/midi_file.hpp"
#include "model/lstm_chord_model.hpp"

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include <benchmark/benchmark.h>

namespace {

using namespace duet;

constexpr double kRate = 48000.0;
constexpr std::uint32_t kPeriod = 64;

model::LstmChordModel& shipped_model() {
    static model::LstmChordModel m = model::LstmChordModel::load(
        std::filesystem::path(DUET_SOURCE_DIR) / "resources/models/chord-lstm.duetlstm");
    return m;
}

/// 16 bars of eighth notes up and down a C major scale at 100 BPM, cut into 64-frame periods.
std::vector<std::vector<midi::MidiEvent>> performance_blocks() {
    const int scale[] = {60, 62, 64, 65, 67, 69, 71, 72, 71, 69, 67, 65, 64, 62};
    std::vector<midi::Note> notes;
    for (int i = 0; i < 128; ++i) {
        midi::Note n;
        n.pitch = static_cast<std::uint8_t>(scale[i % 14]);
        n.on = 0.1 + 0.3 * i;
        n.off = n.on + 0.25;
        notes.push_back(n);
    }
    const auto messages = accompany::to_messages(notes, kRate);
    const auto periods = static_cast<std::size_t>(messages.back().frame / kPeriod + 2 * 750);
    std::vector<std::vector<midi::MidiEvent>> blocks(periods);
    for (const auto& m : messages) {
        midi::MidiEvent e = m.message;
        e.frame = static_cast<std::uint32_t>(m.frame % kPeriod);
        blocks[static_cast<std::size_t>(m.frame / kPeriod)].push_back(e);
    }
    return blocks;
}

/// Arg 0: listening (the default), arg 1: the paper's bar chord.
accompany::Settings settings(std::int64_t rule = 0) {
    accompany::Settings s;
    s.harmony = rule == 0 ? accompany::Harmony::listen : accompany::Harmony::bar;
    s.tempo_bpm = 100.0;
    s.decision = accompany::DecisionMode::anticipate;
    s.lead = 0.1;
    return s;
}

/// The indices of the periods in which the engine decides a bar.
std::vector<std::size_t> decision_periods(const std::vector<std::vector<midi::MidiEvent>>& blocks,
                                          std::int64_t rule) {
    accompany::Engine engine(kRate, settings(rule), &shipped_model());
    std::vector<std::size_t> found;
    for (std::size_t i = 0; i < blocks.size(); ++i) {
        engine.process(kPeriod, blocks[i]);
        while (engine.reports().try_pop())
            found.push_back(i);
    }
    return found;
}

void BM_EngineEveryPeriod(benchmark::State& state) {
    const auto blocks = performance_blocks();
    auto engine =
        std::make_unique<accompany::Engine>(kRate, settings(state.range(0)), &shipped_model());
    std::size_t i = 0;
    for (auto _ : state) {
        if (i == blocks.size()) {
            state.PauseTiming();
            engine = std::make_unique<accompany::Engine>(kRate, settings(state.range(0)),
                                                         &shipped_model());
            i = 0;
            state.ResumeTiming();
        }
        engine->process(kPeriod, blocks[i++]);
        benchmark::DoNotOptimize(engine->chords().size());
    }
    state.counters["budget_us"] = 1e6 * kPeriod / kRate;
}
BENCHMARK(BM_EngineEveryPeriod)->Arg(0)->Arg(1);

void BM_EngineBarLinePeriod(benchmark::State& state) {
    const auto blocks = performance_blocks();
    const auto decisions = decision_periods(blocks, state.range(0));
    std::unique_ptr<accompany::Engine> engine;
    std::size_t next_decision = decisions.size(), i = 0;
    for (auto _ : state) {
        if (next_decision == decisions.size()) {
            engine = std::make_unique<accompany::Engine>(kRate, settings(state.range(0)),
                                                         &shipped_model());
            next_decision = 0;
            i = 0;
        }
        for (; i < decisions[next_decision]; ++i)
            engine->process(kPeriod, blocks[i]);
        const auto start = std::chrono::steady_clock::now();
        engine->process(kPeriod, blocks[i++]);
        const auto stop = std::chrono::steady_clock::now();
        while (engine->reports().try_pop()) {
        }
        ++next_decision;
        state.SetIterationTime(std::chrono::duration<double>(stop - start).count());
    }
    state.counters["budget_us"] = 1e6 * kPeriod / kRate;
    state.counters["bar_lines"] = static_cast<double>(decisions.size());
}
BENCHMARK(BM_EngineBarLinePeriod)->Arg(0)->Arg(1)->UseManualTime();

/// The thread's CPU time, s.
double thread_cpu_seconds() {
    timespec t{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
    return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// The soak's rehearsal (the demo session looped): Ode to Joy 30 times as the demo's player plays
/// it (±4 % drift over 8 bars, 12 ms jitter; each playback its own seed), two bars' rest between
/// playbacks, into the accompanist at the arm's lead (0.97 s, anticipating) with the shipped
/// LSTM, in JACK periods of 256 frames. Reports the longest and the second longest period by the
/// thread's CPU clock against the period (5333 µs).
void BM_EngineWorstPeriodsOfASoak(benchmark::State& state) {
    const auto written = midi::read_file(std::filesystem::path(DUET_SOURCE_DIR) /
                                         "resources/melodies/ode_to_joy.mid")
                             .all_notes();
    double length = 0.0;
    for (const auto& n : written)
        length = std::max(length, n.off);
    constexpr double kBpm = 100.0;
    std::vector<midi::Note> played;
    for (std::uint32_t k = 0; k < 30; ++k) {
        accompany::HumanizeOptions h;
        h.drift = 0.04;
        h.jitter = 0.012;
        h.seed = 7 + k;
        h.bpm = kBpm;
        const double offset = 1.0 + k * (1.1 * length + 2 * 4 * 60.0 / kBpm);
        for (midi::Note n : accompany::humanize(written, h)) {
            n.on += offset;
            n.off += offset;
            played.push_back(n);
        }
    }
    const auto input = accompany::to_messages(played, kRate);
    accompany::Settings s;
    s.tempo_bpm = kBpm;
    s.decision = accompany::DecisionMode::anticipate;
    s.lead = 0.97;
    constexpr std::uint32_t kSoakPeriod = 256;
    std::vector<double> periods;
    for (auto _ : state) {
        accompany::Engine engine(kRate, s, &shipped_model());
        periods.clear();
        periods.reserve(static_cast<std::size_t>(input.back().frame / kSoakPeriod) + 8192);
        double before = thread_cpu_seconds();
        accompany::run_offline(engine, input, kSoakPeriod, 30.0, [&](const accompany::Engine&) {
            const double now = thread_cpu_seconds();
            periods.push_back(now - before);
            before = thread_cpu_seconds();
        });
    }
    std::partial_sort(periods.begin(), periods.begin() + 2, periods.end(), std::greater<>());
    state.counters["periods"] = static_cast<double>(periods.size());
    state.counters["longest_us"] = 1e6 * periods[0];
    state.counters["second_us"] = 1e6 * periods[1];
    state.counters["budget_us"] = 1e6 * kSoakPeriod / kRate;
}
BENCHMARK(BM_EngineWorstPeriodsOfASoak)->Unit(benchmark::kMillisecond)->Iterations(3);

} // namespace
