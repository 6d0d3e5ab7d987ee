// Offline render of a session through the real plugin chain (engine::OfflineRehearsal over
// host::OfflineGraph): a 3-minute melody played by the built-in player into the accompanist (the
// shipped LSTM, listening), the meter on, with or without the robot's arm simulated at 125 or
// 500 Hz. Reports how many times faster than real time the take was rendered ("x_real_time"),
// the plugins' instantiation included.
#include "engine/demo.hpp"
#include "engine/offline_rehearsal.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <string>

#include <benchmark/benchmark.h>

namespace {

using namespace duet;

/// 3 minutes at 100 BPM in 4/4 (75 bars): a scale tune in quarters and halves.
std::filesystem::path three_minute_melody() {
    const auto path = std::filesystem::temp_directory_path() / "duet-bench-render-melody.txt";
    std::ofstream out(path);
    out << "title Three minutes\ntempo 100\nmeter 4/4\nvelocity 90\n";
    const char* bars[] = {
        "C4 1 D4 1 E4 1 F4 1 |", "G4 2 E4 2 |", "F4 1 E4 1 D4 1 C4 1 |", "D4 2 G3 2 |",
        "A4 1 G4 1 F4 1 E4 1 |", "F4 2 D4 2 |", "E4 1 D4 1 C4 1 B3 1 |", "C4 4 |"};
    for (int b = 0; b < 75; ++b)
        out << bars[b % 8] << (b % 4 == 3 ? "\n" : " ");
    out << "\n";
    return path;
}

/// Arg 0: no arm; 125 or 500: the arm simulated at that control rate.
void OfflineRender(benchmark::State& state) {
    const auto rate = static_cast<int>(state.range(0));
    engine::Session session = engine::demo_session(three_minute_melody());
    if (rate == 0) {
        std::erase_if(session.plugins, [](const engine::PluginEntry& p) {
            return p.uri == "http://duet-music.org/plugins/robot";
        });
    } else {
        for (engine::PluginEntry& p : session.plugins)
            if (p.uri == "http://duet-music.org/plugins/robot")
                p.controls["controller"] = static_cast<float>(rate);
    }
    engine::OfflineOptions options;
    options.lv2_path = DUET_LV2_DIR;
    double played = 0.0, took = 0.0;
    for (auto _ : state) {
        const auto began = std::chrono::steady_clock::now();
        engine::OfflineRehearsal rehearsal(session, options);
        const engine::RecordedTake take = rehearsal.play();
        benchmark::DoNotOptimize(take.chords.data());
        took += std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
        played += static_cast<double>(rehearsal.graph().clock()) / options.sample_rate;
    }
    state.counters["x_real_time"] = played / took;
    state.counters["take_s"] = played / static_cast<double>(state.iterations());
}
BENCHMARK(OfflineRender)->Arg(0)->Arg(125)->Arg(500)->Unit(benchmark::kSecond)->Iterations(2);

} // namespace
