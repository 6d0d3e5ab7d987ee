#include "engine/demo.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"
#include "meter.lv2/meter_uris.hpp"
#include "paths/paths.hpp"
#include "robot.lv2/robot_uris.hpp"
#include "score/melody_file.hpp"

#include <chrono>
#include <cstdlib>
#include <memory>
#include <optional>
#include <thread>

namespace duet::engine {

std::filesystem::path default_demo_melody() {
    return paths::resource_path("melodies/ode_to_joy.mid");
}

Session demo_session(const std::filesystem::path& melody, const std::string& suffix) {
    const score::Melody written = score::load_melody(melody);
    const auto bpm = static_cast<float>(written.bpm);
    const auto beats = static_cast<float>(written.beats_per_bar);
    Session s;
    s.plugins.push_back({plugins::accompanist::uris::plugin,
                         "Duet Accompanist" + suffix,
                         {{plugins::accompanist::symbols::tempo, bpm},
                          {plugins::accompanist::symbols::beats_per_bar, beats}},
                         {}});
    s.plugins.push_back({plugins::robot::uris::plugin, "Duet Robot" + suffix, {}, {}});
    s.plugins.push_back(
        {plugins::meter::uris::plugin,
         "Duet Meter" + suffix,
         {{plugins::meter::symbols::tempo, bpm}, {plugins::meter::symbols::beats_per_bar, beats}},
         {}});
    s.player.enabled = true;
    s.player.client_name = "Duet Player" + suffix;
    s.player.melody = std::filesystem::absolute(melody).string();
    // The player plays like a person, so that the meters have something to show: the tempo
    // breathes by ±4 % over eight bars and each onset is 12 ms off (sd), the same take every time.
    s.player.drift = 0.04;
    s.player.drift_period_bars = 8.0;
    s.player.jitter = 0.012;
    s.player.seed = 7;
    s.synth.client_name = "Duet Synth" + suffix;
    s.robot.mode = "simulation";
    return s;
}

Session new_session(const std::string& suffix) {
    Session s;
    s.plugins.push_back({plugins::accompanist::uris::plugin, "Duet Accompanist" + suffix, {}, {}});
    s.plugins.push_back({plugins::robot::uris::plugin, "Duet Robot" + suffix, {}, {}});
    s.plugins.push_back({plugins::meter::uris::plugin, "Duet Meter" + suffix, {}, {}});
    s.player.enabled = false;
    s.player.client_name = "Duet Player" + suffix;
    s.synth.client_name = "Duet Synth" + suffix;
    s.robot.mode = "simulation";
    s.keyboard.auto_connect = true;
    return s;
}

void PlaybackLoop::starting(const jack::MidiPlayer& player) {
    wanted_ = player.playbacks() + 1;
    finished_at_.reset();
}

PlaybackLoop::Step PlaybackLoop::step(const jack::MidiPlayer& player, double bar, double elapsed,
                                      const std::function<double()>& next_in) {
    if (!loop_ && seconds_ > 0.0)
        return Step::wait; // the seconds end the run, wherever the player is
    if (!finished_at_ && player.playbacks() >= wanted_ && player.finished())
        finished_at_ = Clock::now();
    if (!finished_at_)
        return Step::wait;
    const double since = std::chrono::duration<double>(Clock::now() - *finished_at_).count();
    // A loop begins no playback once the seconds are up: it ends like a single one.
    const bool again = loop_ && !(seconds_ > 0.0 && elapsed + next_in() >= seconds_);
    if (again)
        return Step::start_again; // booked in tempo: Rehearsal::next_playback
    return since >= 2.0 * bar ? Step::end : Step::wait;
}

PlaybackLoop::Step PlaybackLoop::poll(Rehearsal& rehearsal, double elapsed) {
    jack::MidiPlayer& player = *rehearsal.player();
    std::optional<Rehearsal::NextPlayback> again;
    const Step next = step(player, rehearsal.bar_seconds(), elapsed, [&] {
        again = rehearsal.next_playback();
        return again->in_seconds;
    });
    if (next == Step::start_again) {
        starting(player);
        rehearsal.start_player_at(again->frame);
    }
    return next;
}

PlayResult play_headless(Rehearsal& rehearsal, const PlayOptions& options,
                         const volatile bool* stop) {
    using clock = std::chrono::steady_clock;
    PlayResult result;
    std::unique_ptr<TakeRecorder> recorder;
    if (!options.take_dir.empty() && rehearsal.accompanist()) {
        recorder = std::make_unique<TakeRecorder>(rehearsal);
        // The graph changes asynchronously: start once the recorders are patched in.
        const auto until = clock::now() + std::chrono::seconds(10);
        while (!recorder->connected() && clock::now() < until)
            std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    jack::MidiPlayer* player = rehearsal.player();
    PlaybackLoop loop(options.loop, options.seconds);
    jack_nframes_t start = 0;
    if (player) {
        loop.starting(*player);
        start = rehearsal.start_player(0.5);
    } else if (recorder) {
        start = recorder->now(); // a live take: from now
    }
    const auto began = clock::now();
    for (;;) {
        if (stop && *stop)
            break;
        if (!rehearsal.server_alive()) {
            result.problem = "the JACK server went away: " + rehearsal.server_problem();
            return result;
        }
        rehearsal.poll_and_say();
        if (recorder)
            recorder->poll();
        const double elapsed = std::chrono::duration<double>(clock::now() - began).count();
        if (!options.loop && options.seconds > 0.0 && elapsed >= options.seconds)
            break;
        if (player) {
            if (loop.poll(rehearsal, elapsed) == PlaybackLoop::Step::end)
                break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    result.completed = true;
    if (recorder) {
        result.take = recorder->take(start);
        result.recorder_timings = recorder->process_timings();
        result.files = write_take(result.take, options.take_dir);
        result.take_written = true;
    }
    return result;
}

} // namespace duet::engine
