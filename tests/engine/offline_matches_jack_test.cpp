// One session, two backends: the four-bar session (offline_session.hpp) played on a private jackd
// by Rehearsal and TakeRecorder, and by the offline backend at the same period length. The
// plugins are the same binaries with the same settings and hear the same frames: the chords come
// out at the same frames, and so do the arm's keys. The arm is simulated on the host's clock on
// both: live, each period posts its end to the arm's control thread without waiting, offline the
// host waits for it; its cycles' grid starts at each cue's arrival while the arm is at rest
// (docs/robot-motion.md). Live, a key the control thread computed too late for its period (a
// loaded machine) goes out a period late and the robot counts it (late_keys): such a take, like
// one that overlapped an xrun, measures the machine and is played again, within a budget.
#include "../plugins/clean_takes.hpp"
#include "engine/offline_rehearsal.hpp"
#include "engine/rehearsal.hpp"
#include "engine/take.hpp"
#include "engine_fixture.hpp"
#include "offline_session.hpp"
#include "robot.lv2/robot_uris.hpp"
#include "support/eventually.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>
#include <vector>

namespace duet::engine::test {
namespace {

using duet::test::eventually;
using namespace std::chrono_literals;

class OfflineMatchesJack : public EngineJackTest {
protected:
    ScratchDir scratch{"offline-matches-jack"};
    const std::filesystem::path melody = write_four_bars(scratch.path);

    /// The session played live, from half a second on, until the last chord has sounded. A take
    /// is played again, while the budget lasts, when it overlapped an xrun (JACK keeps time
    /// sample-accurately only without) or when the arm's thread computed a key too late for its
    /// period (the robot's late_keys: it went out a period late); either measures the machine's
    /// load, not the plugins.
    RecordedTake live(bool arm) {
        Rehearsal rehearsal(four_bar_session(melody, arm, suffix), options());
        TakeRecorder recorder(rehearsal);
        EXPECT_TRUE(eventually([&] { return recorder.connected(); }));
        EXPECT_TRUE(eventually([&] {
            return rehearsal.accompanist()->pending_control_changes() == 0 &&
                   rehearsal.meter()->pending_control_changes() == 0;
        }));
        const auto late_keys = [&] {
            return arm ? rehearsal.robot()->control(plugins::robot::symbols::late_keys) : 0.0f;
        };
        const duet::test::CleanTakeBudget budget;
        std::string why;
        for (int played = 0; budget.another(played); ++played) {
            recorder.clear();
            const std::size_t xruns = rehearsal.player()->client().xruns();
            const float late = late_keys();
            const jack_nframes_t start = rehearsal.start_player(0.5);
            // The last chord (bar 5, 8 s after the first note) is released before bar 6's line.
            EXPECT_TRUE(eventually(
                [&] {
                    return static_cast<std::int32_t>(rehearsal.player()->client().frame_time() -
                                                     start) > 48000 * 11;
                },
                60s));
            RecordedTake take = recorder.take(start);
            const std::size_t more_xruns = rehearsal.player()->client().xruns() - xruns;
            const float more_late = late_keys() - late;
            if (more_xruns == 0 && more_late == 0.0f) {
                RecordProperty("takes_played_again", played);
                return take;
            }
            why += "take " + std::to_string(played + 1) + ": " + std::to_string(more_xruns) +
                   " xruns, " + std::to_string(static_cast<int>(more_late)) + " late keys\n";
            EXPECT_TRUE(
                eventually([&] { return rehearsal.accompanist()->control("bar") == 0.0f; }, 30s));
        }
        ADD_FAILURE() << "no clean take within the budget:\n" << why;
        return {};
    }
};

/// Notes by their start, then pitch (a stroke's keys may start in one frame).
std::vector<midi::Note> notes_by_start(std::vector<midi::Note> notes) {
    std::sort(notes.begin(), notes.end(), [](const midi::Note& a, const midi::Note& b) {
        return a.on != b.on ? a.on < b.on : a.pitch < b.pitch;
    });
    return notes;
}

TEST_F(OfflineMatchesJack, TheChordsComeOutAtTheSameFrames) {
    const RecordedTake on_jack = live(false);
    OfflineRehearsal offline(four_bar_session(melody, false), offline_options(1024));
    const RecordedTake rendered = offline.play();
    ASSERT_EQ(rendered.chords.size(), 12u);
    ASSERT_EQ(on_jack.chords.size(), rendered.chords.size());
    for (std::size_t i = 0; i < rendered.chords.size(); ++i) {
        EXPECT_EQ(on_jack.chords[i].pitch, rendered.chords[i].pitch) << i;
        // To the frame: half a frame at 48 kHz.
        EXPECT_NEAR(on_jack.chords[i].on, rendered.chords[i].on, 0.5 / 48000.0) << i;
        EXPECT_NEAR(on_jack.chords[i].off, rendered.chords[i].off, 0.5 / 48000.0) << i;
    }
}

TEST_F(OfflineMatchesJack, TheArmsKeysComeOutAtTheSameFrames) {
    const RecordedTake on_jack = live(true);
    OfflineRehearsal offline(four_bar_session(melody, true), offline_options(1024));
    const RecordedTake rendered = offline.play();
    EXPECT_EQ(offline.robot()->control(plugins::robot::symbols::late_keys), 0.0f);
    ASSERT_EQ(strokes_of(rendered.chords).size(), 4u);
    const std::vector<midi::Note> live_keys = notes_by_start(on_jack.chords);
    const std::vector<midi::Note> offline_keys = notes_by_start(rendered.chords);
    ASSERT_EQ(live_keys.size(), offline_keys.size());
    for (std::size_t i = 0; i < offline_keys.size(); ++i) {
        EXPECT_EQ(live_keys[i].pitch, offline_keys[i].pitch) << i;
        // To the frame: half a frame at 48 kHz.
        EXPECT_NEAR(live_keys[i].on, offline_keys[i].on, 0.5 / 48000.0) << i;
        EXPECT_NEAR(live_keys[i].off, offline_keys[i].off, 0.5 / 48000.0) << i;
    }
}

} // namespace
} // namespace duet::engine::test
