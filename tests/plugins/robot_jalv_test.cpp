// A rehearsal on a real JACK server (private, dummy backend): Duet's MidiPlayer plays Frère
// Jacques into the accompanist under jalv, the accompanist's cue_out goes to the robot plugin under
// a second jalv, driving the arm on Duet's controller emulator over RTDE, and what the emulated
// hand strikes comes back on the robot's keys_out. Every chord the accompanist plays must be struck
// by the hand with the same notes, about when the chord sounds.
#include "accompanist_uris.hpp"
#include "accompany/offline.hpp"
#include "jack/midi_player.hpp"
#include "jack/midi_recorder.hpp"
#include "jalv_process.hpp"
#include "midi/midi_file.hpp"
#include "robot_uris.hpp"
#include "support/eventually.hpp"
#include "support/jack_server.hpp"
#include "support/paths.hpp"

#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <unistd.h>

namespace duet::test {
namespace {

namespace accompanist = plugins::accompanist;
namespace robot_plugin = plugins::robot;
using namespace std::chrono_literals;

constexpr double rate = 48000.0;
// Unique to this test process: tests run side by side on their own servers, and JACK 2 names a
// client's socket after the client, not the server (tests/CMakeLists.txt).
const std::string accompanist_client = "Duet Accompanist " + std::to_string(::getpid());
const std::string robot_client = "Duet Robot " + std::to_string(::getpid());
// The cue lead, above the 0.98 s the arm needs at 125 Hz (and the accompanist's maximum).
constexpr const char* lead = "1.0";

std::string port(const std::string& client, const char* symbol) {
    return client + ":" + symbol;
}

std::vector<jack::MidiEvent> melody(double& bpm) {
    const midi::Sequence sequence = midi::read_file(resource("melodies") / "frere_jacques.mid");
    const midi::Track* track = sequence.find_track("melody");
    EXPECT_NE(track, nullptr);
    bpm = sequence.tempo_map.front().bpm;
    std::vector<jack::MidiEvent> events;
    const double first = track->notes.front().on;
    std::vector<midi::Note> notes = track->notes;
    for (midi::Note& n : notes) {
        n.on -= first;
        n.off -= first;
    }
    for (const accompany::TimedMessage& m : accompany::to_messages(notes, rate))
        events.push_back({static_cast<std::uint32_t>(m.frame), 3, m.message.bytes});
    return events;
}

JalvProcess::Options jalv(const std::string& server, const char* uri, const std::string& client,
                          std::vector<std::string> controls) {
    JalvProcess::Options options;
    options.plugin_uri = uri;
    options.client_name = client;
    options.server = server;
    options.lv2_path = binary_dir() / "lv2";
    options.controls = std::move(controls);
    options.preload = DUET_JALV_PRELOAD;
    return options;
}

JackServer::Options server_options() {
    JackServer::Options options;
    options.period = 1024; // a shared, loaded machine: room before an xrun
    return options;
}

/// Note-on groups (one frame, one chord) as pitch-class sets, by frame.
std::map<std::uint32_t, std::set<int>> chords_of(const std::vector<jack::MidiEvent>& events) {
    std::map<std::uint32_t, std::set<int>> chords;
    for (const jack::MidiEvent& e : events)
        if ((e.bytes[0] & 0xF0) == 0x90 && e.bytes[2] > 0)
            chords[e.frame].insert(e.bytes[1] % 12);
    return chords;
}

TEST(RobotUnderJalv, TheHandStrikesEveryChordTheAccompanistPlays) {
    double bpm = 0.0;
    const std::vector<jack::MidiEvent> human = melody(bpm);
    char tempo[32];
    std::snprintf(tempo, sizeof tempo, "tempo=%g", bpm);
    JackServer server{server_options()};
    JalvProcess accompanist_jalv{
        jalv(server.name(), accompanist::uris::plugin, accompanist_client,
             {tempo, "model=1", std::string("lead=") + lead, "anticipate=1"})};
    JalvProcess robot_jalv{
        jalv(server.name(), robot_plugin::uris::plugin, robot_client, {"mode=1", "cue_lead=0"})};
    jack::MidiPlayer player{human, server.client_name("player"), server.name()};
    jack::MidiRecorder chords{4096, server.client_name("chords"), server.name()};
    jack::MidiRecorder keys{4096, server.client_name("keys"), server.name()};
    const std::string melody_in = port(accompanist_client, accompanist::symbols::melody_in);
    const std::string chords_out = port(accompanist_client, accompanist::symbols::chords_out);
    const std::string cue_out = port(accompanist_client, accompanist::symbols::cue_out);
    const std::string cue_in = port(robot_client, robot_plugin::symbols::cue_in);
    const std::string keys_out = port(robot_client, robot_plugin::symbols::keys_out);
    player.client().connect(player.port_name(), melody_in);
    chords.client().connect(chords_out, chords.port_name());
    player.client().connect(cue_out, cue_in);
    keys.client().connect(keys_out, keys.port_name());

    // The arm runs on the emulator before the take starts.
    const std::vector<std::string> watched = {robot_plugin::symbols::status,
                                              robot_plugin::symbols::lead};
    ASSERT_TRUE(eventually(
        [&] {
            return robot_jalv.monitors(watched).at(robot_plugin::symbols::status) ==
                   robot_plugin::statuses::running;
        },
        60s))
        << robot_jalv.output();
    const float needed = robot_jalv.monitors(watched).at(robot_plugin::symbols::lead);
    ASSERT_LE(needed, std::stof(lead)) << "the arm needs more lead than the accompanist gives";

    player.start_next_period();
    const auto length = std::chrono::seconds(15 + static_cast<long>(human.back().frame / rate));
    ASSERT_TRUE(eventually([&] { return player.finished(); }, length));
    // The last chord sounds a bar after the last note; its strokes come back soon after.
    std::this_thread::sleep_for(8s);
    const auto played = chords_of(chords.drain());
    const auto struck = chords_of(keys.drain());
    ASSERT_FALSE(played.empty());

    int matched = 0;
    double worst = 0.0;
    for (const auto& [frame, notes] : played) {
        // The robot's key comes back one JACK period after the hand struck it.
        const auto near = std::find_if(struck.begin(), struck.end(), [&](const auto& s) {
            return std::abs(static_cast<double>(s.first) - static_cast<double>(frame)) <
                       0.15 * rate &&
                   s.second == notes;
        });
        bool found = near != struck.end();
        // The three notes of one stroke may land in neighbouring frames.
        if (!found) {
            std::set<int> around;
            for (const auto& [f, n] : struck)
                if (std::abs(static_cast<double>(f) - static_cast<double>(frame)) < 0.15 * rate)
                    around.insert(n.begin(), n.end());
            found = around == notes;
        }
        if (found) {
            ++matched;
            if (near != struck.end())
                worst = std::max(
                    worst,
                    std::abs(static_cast<double>(near->first) - static_cast<double>(frame)) / rate);
        }
        EXPECT_TRUE(found) << "the chord at frame " << frame << " was not struck";
    }
    std::printf("robot under jalv: %d of %zu chords struck, worst |offset| %.1f ms\n", matched,
                played.size(), 1000.0 * worst);
    const auto status = robot_jalv.monitors(watched).at(robot_plugin::symbols::status);
    EXPECT_EQ(status, robot_plugin::statuses::running) << robot_jalv.output();
}

} // namespace
} // namespace duet::test
