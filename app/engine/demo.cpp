#include "engine/demo.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"
#include "meter.lv2/meter_uris.hpp"
#include "paths/paths.hpp"
#include "robot.lv2/robot_uris.hpp"
#include "score/melody_file.hpp"

#include <chrono>
#include <cstdint>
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
    jack_nframes_t start = 0;
    if (rehearsal.player())
        start = rehearsal.start_player(0.5);
    else if (recorder)
        start = recorder->now(); // a live take: from now
    const auto began = clock::now();
    const double bar = 60.0 / rehearsal.melody_bpm() * rehearsal.beats_per_bar();
    const auto seconds_since = [](clock::time_point t) {
        return std::chrono::duration<double>(clock::now() - t).count();
    };
    jack::MidiPlayer* player = rehearsal.player();
    std::optional<clock::time_point> finished_at;
    std::optional<clock::time_point> stopped_at; // a loop's end
    std::uint32_t playbacks = 1; // started; a restart counts once the process thread takes it
    for (;;) {
        if (stop && *stop)
            break;
        if (!rehearsal.server_alive()) {
            result.problem = "the JACK server went away: " + rehearsal.server_problem();
            return result;
        }
        if (recorder)
            recorder->poll();
        if (player && !finished_at && player->playbacks() >= playbacks && player->finished())
            finished_at = clock::now();
        if (stopped_at) {
            if (seconds_since(*stopped_at) >= 2.0 * bar)
                break;
        } else if (options.loop && player) {
            // No playback begins once the seconds are up; the one playing goes to its end.
            const bool time_up = options.seconds > 0.0 && seconds_since(began) >= options.seconds;
            if (finished_at && time_up) {
                stopped_at = finished_at;
            } else if (finished_at && seconds_since(*finished_at) >= bar) {
                player->start_next_period();
                ++playbacks;
                finished_at.reset();
            }
        } else if (options.seconds > 0.0) {
            if (seconds_since(began) >= options.seconds)
                break;
        } else if (finished_at && seconds_since(*finished_at) >= 2.0 * bar) {
            break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
    result.completed = true;
    if (recorder) {
        result.take = recorder->take(start);
        result.files = write_take(result.take, options.take_dir);
        result.take_written = true;
    }
    return result;
}

} // namespace duet::engine
