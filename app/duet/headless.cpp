// duet --headless: the rehearsal engine without a window.
//   duet --headless --session FILE [--seconds N] [--take DIR] [--save-session FILE]
//   duet --headless --demo [--melody FILE] [--take DIR] [--seconds N]
#include "headless.hpp"

#include "engine/demo.hpp"
#include "engine/rehearsal.hpp"
#include "engine/session.hpp"
#include "engine/session_document.hpp"
#include "memory.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <thread>

namespace duet::app {

namespace {

volatile bool interrupted = false;

void on_signal(int) {
    interrupted = true;
}

/// A session without a take: runs until the seconds are up, the melody has been played (with its
/// last chord), or Ctrl-C; when the server goes away, waits for it to return and reopens the
/// session as it was (a melody then starts again from the beginning).
int run_supervised(const engine::Session& session, const std::filesystem::path& file,
                   engine::RehearsalOptions options, double seconds, bool loop,
                   const std::optional<std::string>& save_to) {
    using namespace duet::engine;
    using clock = std::chrono::steady_clock;
    SessionDocument document(std::move(options), 20);
    document.open(session, file);
    Supervisor& supervisor = *document.supervisor();
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    const auto began = clock::now();
    PlaybackLoop loop_state(loop, seconds);
    const auto start = [&] {
        if (Rehearsal* r = supervisor.rehearsal(); r && r->player()) {
            loop_state.starting(*r->player());
            r->start_player(0.5);
            std::printf("playing %s\n", r->melody_path().string().c_str());
        }
    };
    start();
    if (!supervisor.rehearsal()->player() && seconds == 0.0)
        std::printf("running; Ctrl-C stops\n");
    std::fflush(stdout);
    while (!interrupted) {
        const auto event = supervisor.tick();
        if (event == Supervisor::Event::restored)
            start();
        const double elapsed = std::chrono::duration<double>(clock::now() - began).count();
        Rehearsal* r = supervisor.rehearsal();
        if (r)
            r->poll_and_say();
        const bool playing = r && r->player();
        if (seconds > 0.0 && elapsed >= seconds && !(loop && playing))
            break;
        if (playing) {
            if (loop_state.poll(*r, elapsed) == PlaybackLoop::Step::end)
                break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    if (save_to) {
        supervisor.refresh();
        document.save(*save_to);
        std::printf("saved the session to %s\n", save_to->c_str());
    }
    return 0;
}

/// The bars of the player's melody that hold an onset, on the grid of its written tempo from its
/// first note (the meter's bars).
int bars_with_onsets(const engine::Rehearsal& rehearsal) {
    const auto& notes = rehearsal.performance();
    if (notes.empty())
        return 0;
    const double bar = rehearsal.bar_seconds();
    const double first = notes.front().on;
    std::set<long> bars;
    for (const midi::Note& n : notes)
        bars.insert(std::lround(std::floor((n.on - first) / bar + 1e-6)));
    return static_cast<int>(bars.size());
}

} // namespace

engine::RehearsalOptions rehearsal_options(const Arguments& args) {
    engine::RehearsalOptions options;
    options.server.name = args.value("--server").value_or("");
    options.server.may_start = !args.has("--no-start-server");
    options.server.backend = args.value("--backend").value_or("auto");
    options.helper_suffix = args.value("--name-suffix").value_or("");
    return options;
}

int run_headless(const Arguments& args) {
    using namespace duet::engine;
    if (args.has("--demo") == args.has("--session"))
        throw UsageError("headless, give either --session FILE or --demo");
    if (args.has("--screenshot"))
        throw UsageError("--screenshot takes a picture of the window: leave out --headless");

    PlayOptions play;
    play.seconds = args.seconds();
    play.loop = args.has("--loop");
    RehearsalOptions options = rehearsal_options(args);
    options.say = [](const std::string& line) {
        std::printf("%s\n", line.c_str());
        std::fflush(stdout);
    };

    Session session;
    if (args.has("--demo")) {
        const std::filesystem::path melody = args.value("--melody")
                                                 ? std::filesystem::path(*args.value("--melody"))
                                                 : default_demo_melody();
        session = demo_session(melody, args.value("--name-suffix").value_or(""));
        play.take_dir = args.value("--take").value_or("duet-take");
    } else {
        const std::filesystem::path file = *args.value("--session");
        session = Session::load(file); // validated completely before anything opens
        options.base_dir = std::filesystem::absolute(file).parent_path();
        if (const auto take = args.value("--take"))
            play.take_dir = *take;
        std::printf("session: %s\n", file.string().c_str());
    }

    lock_memory_before_the_clients();
    if (args.has("--session") && play.take_dir.empty())
        return run_supervised(session, *args.value("--session"), options, play.seconds, play.loop,
                              args.value("--save-session"));

    Rehearsal rehearsal(session, options);
    std::signal(SIGINT, on_signal);
    std::signal(SIGTERM, on_signal);
    if (rehearsal.player())
        std::printf("playing %s\n", rehearsal.melody_path().string().c_str());
    else if (play.seconds == 0.0)
        std::printf("running; Ctrl-C stops\n");
    std::fflush(stdout);
    const PlayResult result = play_headless(rehearsal, play, &interrupted);
    if (!result.completed) {
        std::fprintf(stderr, "duet: %s\n", result.problem.c_str());
        return 1;
    }
    if (result.take_written) {
        // A note the recorder saw start and never saw end is still sounding: at the end of a
        // take (its last chord over) it is a stuck note.
        std::printf("take: %zu melody notes, %zu chord notes, %zu still sounding at the end\n",
                    result.take.melody.size(), result.take.chords.size(),
                    result.take.still_sounding);
        for (const char* symbol : {"bars_measured", "mean_abs_tg", "si", "mae"})
            if (const auto it = result.take.meter.find(symbol); it != result.take.meter.end())
                std::printf("meter: %s = %g\n", symbol, it->second);
        if (const auto it = result.take.accompanist.find("bar");
            it != result.take.accompanist.end())
            std::printf("accompanist: bar = %g\n", it->second);
        std::printf("%s\n", rehearsal.arm_link().describe().c_str());
        if (const jack::MidiPlayer* player = rehearsal.player()) {
            const int bars = bars_with_onsets(rehearsal);
            std::printf("player: %u playbacks of %d bars, %u bars played, %zu late events, %zu "
                        "dropped\n",
                        player->playbacks(), bars, player->playbacks() * bars,
                        player->late_events(), player->dropped_events());
        }
        // Each client's callbacks: their own work (the thread's CPU time), which can make a
        // cycle late, and their wall time, which includes waiting for the machine.
        auto timings = rehearsal.process_timings();
        timings.insert(timings.end(), result.recorder_timings.begin(),
                       result.recorder_timings.end());
        for (const auto& [name, t] : timings) {
            std::printf("process: %s: %llu periods; work mean %.3f ms, longest %.3f ms, %llu "
                        "over; %llu blocked; wall mean %.3f ms, longest %.3f ms, %llu over; %llu "
                        "late by itself\n",
                        name.c_str(), static_cast<unsigned long long>(t.calls), t.work.mean * 1e3,
                        t.work.longest * 1e3, static_cast<unsigned long long>(t.work.over_period),
                        static_cast<unsigned long long>(t.blocked), t.wall.mean * 1e3,
                        t.wall.longest * 1e3, static_cast<unsigned long long>(t.wall.over_period),
                        static_cast<unsigned long long>(t.late_by_itself));
        }
        // When each late one came (the latest of them), to set beside the machine's stalls.
        for (const auto& [name, t] : timings)
            for (const jack::LateCallback& late : t.latest_late)
                std::printf("late: %s: at %.6f s, work %.3f ms, wall %.3f ms\n", name.c_str(),
                            late.began, late.work * 1e3, late.wall * 1e3);
        // The cycles each client did not run (the latest of them), on the take's clock: MIDI
        // that reached a client only in them never came to it.
        for (const auto& [name, t] : timings) {
            std::printf("skipped: %s: %llu times, %llu frames\n", name.c_str(),
                        static_cast<unsigned long long>(t.skips),
                        static_cast<unsigned long long>(t.frames_skipped));
            for (const jack::SkippedCycles& skip : t.latest_skips) {
                const auto since = static_cast<std::int32_t>(skip.from - result.take.start_frame);
                std::printf("skip: %s: at %.6f s of the take, %u frames, noticed at %.6f s\n",
                            name.c_str(), since / result.take.sample_rate, skip.frames,
                            skip.noticed);
            }
        }
        std::printf("wrote %s\nwrote %s\n", result.files.midi.string().c_str(),
                    result.files.json.string().c_str());
        if (!result.files.wav.empty())
            std::printf("wrote %s\n", result.files.wav.string().c_str());
    }
    if (const auto file = args.value("--save-session")) {
        rehearsal.capture().save(*file);
        std::printf("saved the session to %s\n", file->c_str());
    }
    return 0;
}

} // namespace duet::app
