// One session, two backends: the four-bar session (offline_session.hpp) played on a private jackd
// by Rehearsal and TakeRecorder, and by the offline backend at the same period length. The
// plugins are the same binaries with the same settings and hear the same frames: the chords come
// out at the same frames. The arm's keys: live, its simulation runs on the steady clock beside
// JACK's, at other phases of the periods, and a key its thread computed late goes out a period
// later; so they agree to within a period of the server and a control cycle.
#include "engine/offline_rehearsal.hpp"
#include "engine/rehearsal.hpp"
#include "engine/take.hpp"
#include "engine_fixture.hpp"
#include "offline_session.hpp"
#include "support/eventually.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace duet::engine::test {
namespace {

using duet::test::eventually;
using namespace std::chrono_literals;

class OfflineMatchesJack : public EngineJackTest {
protected:
    ScratchDir scratch{"offline-matches-jack"};
    const std::filesystem::path melody = write_four_bars(scratch.path);

    /// The session played live, from half a second on, until the last chord has sounded; a take
    /// that overlapped an xrun is played again (JACK keeps time sample-accurately only without).
    RecordedTake live(bool arm) {
        Rehearsal rehearsal(four_bar_session(melody, arm, suffix), options());
        TakeRecorder recorder(rehearsal);
        EXPECT_TRUE(eventually([&] { return recorder.connected(); }));
        EXPECT_TRUE(eventually([&] {
            return rehearsal.accompanist()->pending_control_changes() == 0 &&
                   rehearsal.meter()->pending_control_changes() == 0;
        }));
        for (int attempt = 0; attempt < 3; ++attempt) {
            recorder.clear();
            const std::size_t xruns = rehearsal.player()->client().xruns();
            const jack_nframes_t start = rehearsal.start_player(0.5);
            // The last chord (bar 5, 8 s after the first note) is released before bar 6's line.
            EXPECT_TRUE(eventually(
                [&] {
                    return static_cast<std::int32_t>(rehearsal.player()->client().frame_time() -
                                                     start) > 48000 * 11;
                },
                60s));
            RecordedTake take = recorder.take(start);
            if (rehearsal.player()->client().xruns() == xruns)
                return take;
            EXPECT_TRUE(
                eventually([&] { return rehearsal.accompanist()->control("bar") == 0.0f; }, 30s));
        }
        ADD_FAILURE() << "every take overlapped an xrun";
        return {};
    }
};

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

TEST_F(OfflineMatchesJack, TheArmsKeysAgreeToWithinAPeriodAndAControlCycle) {
    const RecordedTake on_jack = live(true);
    OfflineRehearsal offline(four_bar_session(melody, true), offline_options(1024));
    const RecordedTake rendered = offline.play();
    const std::vector<Stroke> live_strokes = strokes_of(on_jack.chords);
    const std::vector<Stroke> offline_strokes = strokes_of(rendered.chords);
    ASSERT_EQ(offline_strokes.size(), 4u);
    ASSERT_EQ(live_strokes.size(), offline_strokes.size());
    double largest = 0.0;
    for (std::size_t i = 0; i < offline_strokes.size(); ++i) {
        EXPECT_EQ(live_strokes[i].pitch_classes, offline_strokes[i].pitch_classes) << i;
        EXPECT_NEAR(live_strokes[i].time, offline_strokes[i].time,
                    static_cast<double>(server.period()) / 48000.0 + 0.008)
            << i;
        largest = std::max(largest, std::abs(live_strokes[i].time - offline_strokes[i].time));
    }
    RecordProperty("largest_difference_us", static_cast<int>(std::lround(largest * 1e6)));
}

} // namespace
} // namespace duet::engine::test
