// The arm's side of the patch (engine::ArmLink) on a private jackd with the project's plugins:
// one lead, derived from the arm and followed live; one partner, heard and measured, never
// doubled; and the default session's arm landing on the human's downbeats.
#include "accompanist.lv2/accompanist_uris.hpp"
#include "engine/arm_link.hpp"
#include "engine/demo.hpp"
#include "engine/rehearsal.hpp"
#include "engine/take.hpp"
#include "engine_fixture.hpp"
#include "jack/midi_player.hpp"
#include "midi/cue_lead.hpp"
#include "robot.lv2/robot_uris.hpp"
#include "score/melody_file.hpp"
#include "support/eventually.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

namespace duet::engine::test {
namespace {

namespace acc = duet::plugins::accompanist;
namespace rob = duet::plugins::robot;
using duet::test::eventually;
using namespace std::chrono_literals;

class ArmLinkTest : public EngineJackTest {
public:
    using EngineJackTest::options;
    using EngineJackTest::suffix;

    Session demo() const { return demo_session(melody(), suffix); }
    std::string port(const std::string& client, const char* symbol) const {
        return client + suffix + ":" + symbol;
    }
    std::string chords_out() const { return port("Duet Accompanist", acc::symbols::chords_out); }
    std::string keys_out() const { return port("Duet Robot", rob::symbols::keys_out); }
    std::string synth_in() const { return "Duet Synth" + suffix + ":midi_in"; }
    std::string partner_in() const { return "Duet Meter" + suffix + ":partner_in"; }

    /// The sources of `destination` among Duet's partner sources and `extra`.
    std::vector<std::string> fed(const std::string& destination,
                                 const std::vector<std::string>& extra = {}) {
        std::vector<std::string> sources;
        std::vector<std::string> candidates = {chords_out(), keys_out()};
        candidates.insert(candidates.end(), extra.begin(), extra.end());
        for (const std::string& s : candidates)
            if (observer.connected(s, destination))
                sources.push_back(s);
        return sources;
    }
};

// The arm's required lead to the millisecond above, as the accompanist must be told it.
float lead_for(const host::JackInstance& arm) {
    return static_cast<float>(midi::cue_lead::milliseconds(arm.control(rob::symbols::lead)) /
                              1000.0);
}

TEST_F(ArmLinkTest, TheAccompanistAnticipatesByTheLeadTheArmNeeds) {
    Rehearsal rehearsal(demo(), options());
    host::JackInstance& arm = *rehearsal.robot();
    host::JackInstance& accompanist = *rehearsal.accompanist();
    ASSERT_GT(arm.control(rob::symbols::lead), 0.5f) << "the arm reported no lead on opening";
    // Told before the first note: the constructor waited for the arm's figure.
    EXPECT_FLOAT_EQ(accompanist.control(acc::symbols::lead), lead_for(arm));
    EXPECT_EQ(accompanist.control(acc::symbols::anticipate), 1.0f);
    const ArmLinkState& state = rehearsal.arm_link().state();
    EXPECT_TRUE(state.arm_active);
    EXPECT_EQ(state.mode, "simulation");
    EXPECT_EQ(state.partner, PartnerSource::arm_keys);

    // A longer servo lookahead delays every stroke: the arm asks for more, and the accompanist
    // follows without anyone setting it.
    const float before = accompanist.control(acc::symbols::lead);
    arm.set_control(rob::symbols::lookahead, 0.05f);
    ASSERT_TRUE(eventually(
        [&] {
            rehearsal.poll();
            return arm.control(rob::symbols::lead) > before + 0.005f &&
                   accompanist.control(acc::symbols::lead) == lead_for(arm);
        },
        30s))
        << "lead " << arm.control(rob::symbols::lead) << " s, the accompanist's "
        << accompanist.control(acc::symbols::lead);

    // Bypassed, the arm is out of the patch: no lead, and the chords are heard again.
    arm.set_bypassed(true);
    EXPECT_TRUE(rehearsal.poll());
    EXPECT_EQ(accompanist.control(acc::symbols::lead), 0.0f);
    EXPECT_EQ(accompanist.control(acc::symbols::anticipate), 0.0f);
    EXPECT_FALSE(rehearsal.arm_link().state().arm_active);
}

TEST_F(ArmLinkTest, WhatSoundsIsWhatIsMeasuredAndNothingIsDoubled) {
    Rehearsal rehearsal(demo(), options());
    // Simulation: the arm's keys sound and are measured, the chords go to neither.
    EXPECT_TRUE(eventually([&] {
        return fed(synth_in()) == std::vector<std::string>{keys_out()} &&
               fed(partner_in()) == std::vector<std::string>{keys_out()};
    }));
    EXPECT_EQ(rehearsal.arm_link().state().partner_port, keys_out());

    // The cues unpatched from the arm (qjackctl): no arm is active, the chords are the partner.
    observer.disconnect(port("Duet Accompanist", acc::symbols::cue_out),
                        port("Duet Robot", rob::symbols::cue_in));
    EXPECT_TRUE(rehearsal.poll());
    EXPECT_EQ(rehearsal.arm_link().state().partner, PartnerSource::chords);
    EXPECT_EQ(fed(synth_in()), std::vector<std::string>{chords_out()});
    EXPECT_EQ(fed(partner_in()), std::vector<std::string>{chords_out()});
    EXPECT_EQ(rehearsal.accompanist()->control(acc::symbols::lead), 0.0f);

    // Patched again, in robot mode: the real piano sounds, so the synth gets nothing of Duet's;
    // with no piano named nothing is measured, and the user is told so.
    observer.connect(port("Duet Accompanist", acc::symbols::cue_out),
                     port("Duet Robot", rob::symbols::cue_in));
    rehearsal.robot()->set_control(rob::symbols::mode, rob::modes::robot);
    EXPECT_TRUE(rehearsal.poll());
    EXPECT_EQ(rehearsal.arm_link().state().partner, PartnerSource::none);
    EXPECT_TRUE(fed(synth_in()).empty());
    EXPECT_TRUE(fed(partner_in()).empty());
    EXPECT_NE(rehearsal.arm_link().describe().find("piano"), std::string::npos)
        << rehearsal.arm_link().describe();

    // The piano's MIDI out, named: it is the partner the meter measures (and not the synth's).
    jack::MidiPlayer piano({}, server.client_name("piano"), server.name());
    rehearsal.set_piano_port(piano.port_name());
    const std::vector<std::string> foreign = rehearsal.foreign_midi_outputs();
    EXPECT_NE(std::find(foreign.begin(), foreign.end(), piano.port_name()), foreign.end());
    EXPECT_TRUE(rehearsal.poll());
    EXPECT_EQ(rehearsal.arm_link().state().partner, PartnerSource::piano);
    EXPECT_EQ(fed(partner_in(), {piano.port_name()}), std::vector<std::string>{piano.port_name()});
    EXPECT_TRUE(fed(synth_in(), {piano.port_name()}).empty());
    // It is the session's, and comes back with it.
    EXPECT_EQ(rehearsal.capture().robot.piano_port, piano.port_name());
}

/// How the arm's struck keys met the human's downbeats in one take.
struct DownbeatFit {
    int downbeats = 0;   ///< written downbeats (bar 2 on) that have a melody note
    int struck = 0;      ///< of those, the ones the arm struck within a quarter of a beat
    int within_half = 0; ///< ... within half a beat (not on another beat)
    double mean = 1.0, worst = 0.0; ///< |TG| = |t_human − t_arm| within half a beat, s
    float late_cues = 0.0f;
};

/// One take of the default session, and whether it overlapped an xrun or a late event (JACK keeps
/// time sample-accurately only in periods without one).
struct DefaultSessionTake {
    RecordedTake take;
    float late_cues = 0.0f;
    double bar = 0.0;
    std::size_t xruns = 0, late_events = 0; ///< during the take
    [[nodiscard]] bool clean() const { return xruns == 0 && late_events == 0; }
};

DefaultSessionTake take_default_session(ArmLinkTest& t, double drift, double jitter) {
    Session session = demo_session(default_demo_melody(), t.suffix);
    session.player.drift = drift;
    session.player.jitter = jitter;
    Rehearsal rehearsal(session, t.options());
    TakeRecorder recorder(rehearsal);
    EXPECT_TRUE(eventually([&] { return recorder.connected(); }));
    EXPECT_TRUE(eventually([&] {
        rehearsal.poll();
        return rehearsal.accompanist()->pending_control_changes() == 0 &&
               rehearsal.robot()->pending_control_changes() == 0;
    }));
    jack::MidiPlayer& player = *rehearsal.player();
    const std::size_t xruns = player.client().xruns();
    const std::size_t late = player.late_events();
    const jack_nframes_t start = rehearsal.start_player(0.5);
    EXPECT_TRUE(
        eventually([&] { return player.start_frame() == start && player.finished(); }, 180s));
    DefaultSessionTake out;
    out.bar = rehearsal.bar_seconds();
    std::this_thread::sleep_for(std::chrono::duration<double>(2.0 * out.bar)); // the last chord
    out.take = recorder.take(start);
    out.late_cues = rehearsal.robot()->control(rob::symbols::late_cues);
    out.xruns = player.client().xruns() - xruns;
    out.late_events = player.late_events() - late;
    EXPECT_EQ(out.take.partner, "the arm's keys");
    EXPECT_EQ(out.take.partner_source, t.keys_out());
    return out;
}

// The default session on a private jackd, its player drifting by ±`drift` over 8 bars with
// `jitter` s of onset jitter: the player → the accompanist → the arm in simulation, whose keys
// are what the human hears and what the take records as the partner. For each bar whose written
// downbeat has a melody note, the arm's stroke nearest the human's downbeat (TG = t_human − t_arm
// at the heavy beat).
DownbeatFit measure_downbeats(const DefaultSessionTake& played, double drift, double jitter) {
    const score::Melody written = score::load_melody(default_demo_melody());
    const RecordedTake& take = played.take;
    const double bar = played.bar;
    DownbeatFit fit;
    fit.late_cues = played.late_cues;
    if (take.melody.size() != written.notes.size()) {
        ADD_FAILURE() << take.melody.size() << " melody notes recorded of " << written.notes.size();
        return fit;
    }
    // The recorded melody note i is written note i (the jitter reorders nothing here).
    const double first = written.notes.front().on;
    double sum = 0.0;
    for (std::size_t i = 0; i < written.notes.size(); ++i) {
        const double position = (written.notes[i].on - first) / bar;
        const double nearest = std::round(position);
        if (std::abs(position - nearest) > 1e-6 || nearest < 1.0)
            continue; // not a downbeat, or bar 1 (no chord yet)
        ++fit.downbeats;
        const double human = take.melody[i].on;
        double best = 1e9;
        for (const midi::Note& key : take.chords)
            if (std::abs(human - key.on) < std::abs(best))
                best = human - key.on;
        const double beat = bar / written.beats_per_bar;
        if (std::abs(best) >= 0.5 * beat)
            continue; // on another beat
        ++fit.within_half;
        if (std::abs(best) <= 0.25 * beat)
            ++fit.struck;
        sum += std::abs(best);
        fit.worst = std::max(fit.worst, std::abs(best));
    }
    if (fit.within_half > 0)
        fit.mean = sum / fit.within_half;
    std::printf("default session, drift %.2f, jitter %.0f ms: %d of %d downbeats struck by the "
                "arm within a quarter beat (%d within half a beat), mean |TG| %.1f ms, worst "
                "%.1f ms, %g late cues\n",
                drift, 1000.0 * jitter, fit.struck, fit.downbeats, fit.within_half,
                1000.0 * fit.mean, 1000.0 * fit.worst, fit.late_cues);
    ::testing::Test::RecordProperty("mean_abs_tg_ms", std::to_string(1000.0 * fit.mean));
    ::testing::Test::RecordProperty("worst_abs_tg_ms", std::to_string(1000.0 * fit.worst));
    return fit;
}

/// The default session played and measured; a take that overlapped an xrun or a late event (a
/// loaded machine stalling the dummy driver: the take then measures the machine, not the arm)
/// and missed what `holds` asks is played again, at most three times in all.
template <typename Holds>
DownbeatFit play_default_session(ArmLinkTest& t, double drift, double jitter, Holds holds) {
    constexpr int attempts = 3;
    DownbeatFit fit;
    for (int attempt = 0; attempt < attempts; ++attempt) {
        const DefaultSessionTake played = take_default_session(t, drift, jitter);
        fit = measure_downbeats(played, drift, jitter);
        if (holds(fit) || played.clean())
            return fit;
        std::printf("take %d overlapped %zu xruns and %zu late events and missed: played again\n",
                    attempt + 1, played.xruns, played.late_events);
    }
    return fit;
}

// As the demo plays (±4 %, 12 ms): every downbeat within a quarter beat, near the player's own
// jitter, on the arm's required lead with no cue late.
TEST_F(ArmLinkTest, TheDefaultSessionsArmLandsOnTheHumansDownbeats) {
    // 27–29 ms measured; the margin is for a loaded machine delaying the arm's thread.
    const auto holds = [](const DownbeatFit& f) {
        return f.downbeats > 8 && f.struck == f.downbeats && f.mean < 0.045 && f.late_cues == 0.0f;
    };
    const DownbeatFit fit = play_default_session(*this, 0.04, 0.012, holds);
    ASSERT_GT(fit.downbeats, 8);
    EXPECT_EQ(fit.struck, fit.downbeats);
    EXPECT_LT(fit.mean, 0.045);
    EXPECT_EQ(fit.late_cues, 0.0f);
}

// A player drifting hard (±20 % over 8 bars, 15 ms): committed a second ahead, a stroke cannot
// follow such a swing on time (docs/lead-and-partner.md gives the figures), but the arm keeps the
// beat: no downbeat is struck on another beat, and no cue is late.
TEST_F(ArmLinkTest, UnderAStrongDriftTheArmKeepsTheBeat) {
    const auto holds = [](const DownbeatFit& f) {
        return f.downbeats > 8 && f.within_half == f.downbeats && f.struck >= f.downbeats * 3 / 4 &&
               f.mean < 0.12 && f.late_cues == 0.0f;
    };
    const DownbeatFit fit = play_default_session(*this, 0.2, 0.015, holds);
    ASSERT_GT(fit.downbeats, 8);
    EXPECT_EQ(fit.within_half, fit.downbeats);
    EXPECT_GE(fit.struck, fit.downbeats * 3 / 4);
    EXPECT_LT(fit.mean, 0.12);
    EXPECT_EQ(fit.late_cues, 0.0f);
}

} // namespace
} // namespace duet::engine::test
