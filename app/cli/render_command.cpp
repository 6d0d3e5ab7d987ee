// duet-cli render: a session played offline through the plugin chain, written as a take.
#include "accompanist.lv2/accompanist_uris.hpp"
#include "accompany/settings.hpp"
#include "args.hpp"
#include "command.hpp"
#include "engine/demo.hpp"
#include "engine/offline_rehearsal.hpp"
#include "engine/take.hpp"
#include "meter.lv2/meter_uris.hpp"
#include "music/chord.hpp"
#include "music/key.hpp"
#include "robot.lv2/robot_uris.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

namespace duet::cli {

namespace {

namespace acc = duet::plugins::accompanist;
namespace met = duet::plugins::meter;
namespace rob = duet::plugins::robot;

constexpr const char* kUsage = R"(usage: duet-cli render MELODY -o DIR [options]
       duet-cli render --demo [MELODY] -o DIR [options]
       duet-cli render --session SESSION [MELODY] -o DIR [options]

Plays a session through the LV2 plugins the live rehearsal runs (player -> accompanist -> robot,
its arm simulated, -> meter), hosted offline: period by period on a simulated clock, faster than
real time. Writes the take as a live rehearsal does: DIR/take.mid (tracks "Melody" and
"Accompaniment": what the human hears, the arm's keys, or the chords without an arm), DIR/take.json
(the strokes, the analysis, the meter's readings and per-bar messages, the accompanist's decisions
and settings) and DIR/take.wav (the session's synth soundfont).

The session:
  MELODY                  alone: the demo session's plugins and patch for MELODY (a Standard MIDI
                          File, its track "melody" or else its first with notes, or a Duet score
                          text .txt), the player steady (no drift, no jitter) unless asked below
  --demo                  the demo session (`duet --demo`'s): its player drifts +-4 % over 8 bars
                          with 12 ms of jitter; MELODY (default: the bundled Ode to Joy) is its
                          melody
  --session FILE          a session the window or `duet --save-session` wrote: its plugins, their
                          settings and state, its connections, its player; MELODY replaces its
                          melody
  --no-arm                leave the robot out: the chords sound and are measured, decided at the
                          bar line. With the arm (the default, as the demo) the accompanist
                          anticipates by the lead the arm reports it needs, and the arm's keys
                          sound and are measured: the lead is the arm's, not a setting

The accompanist's controls (set by port symbol; the session's otherwise, whose defaults are the
plugin's; the tempo prior and meter of MELODY alone or --demo are the melody's):
  --tempo BPM             tempo prior, 30..300
  --beats-per-bar N       meter, 1..12 (the meter's too)
  --key KEY               the melody's key, e.g. C, G, F#m, or auto (default C)
  --model NAME            lstm (default: the model the plugin's bundle ships) or template
  --strokes N             paper (default: D from the pitch variation), 1, 2 or 4
  --harmony MODE          listen (default: each stroke re-chosen from the bar heard so far, a
                          clash corrected) or bar (the paper: the bar-line chord on every stroke)
  --downbeat-window S     the downbeat stroke may wait S seconds (0..0.04) for the human's
                          downbeat note (default 0)
  --pickup BEATS          the melody begins BEATS before bar 1 (an anacrusis, in half beats),
                          or auto: found from the first bars' long notes (default 0)
  --octave N              octave of the chords' root, MIDI numbering, 1..7 (default 3: C3 = 48)
  --velocity N            chord velocity 1..127, or 0 to follow the melody (default 80)
  --phrase-end BARS       a silence this long ends the phrase, 0.5..16 (default 2)
The player, a simulated human (the session's otherwise):
  --drift F               tempo swings by +-F (0.2: 20 %, up to 0.5) ...
  --drift-period BARS     ... over a sine of BARS bars (default 8)
  --accelerate-at BAR     from bar BAR on (6.5: mid-bar 6) the melody is suddenly ...
  --accelerate-by F       ... F faster (0.2: 20 %; -0.3: 30 % slower)
  --jitter S              Gaussian onset jitter, sd in seconds, up to 0.2
  --seed N                jitter seed (default 1)
The host:
  -o, --output DIR        the take's folder (required)
  --period FRAMES         the host's period (block length), 16..8192 frames (default 256)
  --sample-rate HZ        (default 48000)
  --tail S                s run on after the melody's last note (default 4)
  --no-wav                write MIDI and JSON only

Gone with the engine-only render (each is refused with the reason): --lead and --anticipate (the
arm's link sets both: the lead it needs with the arm, 0 at the bar line with --no-arm), --model-file
(the plugin plays the model in its bundle, accompanist.lv2/chord-lstm.duetlstm), --cue-track (the
cues drive the arm, whose keys the take records), --melody-track (the player plays the track the
live player plays).
)";

/// An option of the engine-only render that has no place in the plugin chain, and why.
struct Retired {
    std::string_view option;
    std::string_view reason;
};

constexpr Retired kRetired[] = {
    {"--lead", "the lead is the arm's: with the arm the accompanist anticipates by what it "
               "reports it needs; with --no-arm the chords are decided at the bar line"},
    {"--anticipate", "the accompanist anticipates while the arm is in the chain (the default), "
                     "and decides at the bar line with --no-arm"},
    {"--model-file", "the accompanist plays the model its bundle ships "
                     "(accompanist.lv2/chord-lstm.duetlstm); --model template for the baseline"},
    {"--cue-track", "the cues drive the arm, and the take records the keys it strikes"},
    {"--melody-track", "the player plays the track named \"melody\", else the first with notes, "
                       "as the live player does"},
};

void refuse_retired(const Args& args) {
    for (const Retired& r : kRetired)
        if (args.has(r.option))
            throw UsageError("render: " + std::string(r.option) +
                             " is gone: " + std::string(r.reason));
}

engine::PluginEntry* first_plugin(engine::Session& session, const char* uri) {
    const auto it = std::find_if(session.plugins.begin(), session.plugins.end(),
                                 [uri](const engine::PluginEntry& p) { return p.uri == uri; });
    return it == session.plugins.end() ? nullptr : &*it;
}

/// The session to play, as the command line names it; `base_dir` is where its relative paths
/// start.
engine::Session chosen_session(const Args& args, std::filesystem::path& base_dir) {
    const auto& melodies = args.positional();
    if (args.has("--session")) {
        if (args.has("--demo"))
            throw UsageError("render: --session or --demo, not both");
        const std::filesystem::path file = *args.value("--session");
        engine::Session session = engine::Session::load(file);
        base_dir = file.parent_path();
        if (!melodies.empty()) {
            session.player.enabled = true;
            session.player.melody = std::filesystem::absolute(melodies.front()).string();
        }
        return session;
    }
    if (args.has("--demo"))
        return engine::demo_session(melodies.empty() ? engine::default_demo_melody()
                                                     : std::filesystem::path(melodies.front()));
    if (melodies.empty())
        throw UsageError("render takes a melody file, --demo or --session\n\n" +
                         std::string(kUsage));
    // The melody alone: the demo's plugins and patch, played steadily.
    engine::Session session = engine::demo_session(melodies.front());
    session.player.drift = 0.0;
    session.player.jitter = 0.0;
    session.player.seed = 1;
    return session;
}

/// The accompanist's controls from the command line, by port symbol, with their values in the
/// plugin's vocabulary; the plugin's own mapping turns them into its engine's settings.
class AccompanistControls {
public:
    AccompanistControls(const Args& args, engine::Session& session)
        : args_(args), session_(session) {}

    void apply() {
        number("--tempo", acc::symbols::tempo, 30, 300);
        if (args_.has("--beats-per-bar")) {
            number("--beats-per-bar", acc::symbols::beats_per_bar, 1, 12, true);
            if (engine::PluginEntry* meter = first_plugin(session_, met::uris::plugin))
                meter->controls[met::symbols::beats_per_bar] =
                    entry("--beats-per-bar").controls[acc::symbols::beats_per_bar];
        }
        if (const auto key = args_.value("--key"))
            set("--key", acc::symbols::key, key_value(*key));
        choice("--model", acc::symbols::model,
               {{"lstm", acc::models::lstm}, {"template", acc::models::template_baseline}});
        choice("--strokes", acc::symbols::strokes,
               {{"paper", 0.0f}, {"1", 1.0f}, {"2", 2.0f}, {"4", 4.0f}});
        choice("--harmony", acc::symbols::listen, {{"listen", 1.0f}, {"bar", 0.0f}});
        number("--downbeat-window", acc::symbols::downbeat_window, 0.0, 0.04);
        if (args_.value_or("--pickup", "") == "auto")
            set("--pickup", acc::symbols::pickup, -1.0f);
        else if (args_.has("--pickup"))
            number("--pickup", acc::symbols::pickup, 0.0, beats_per_bar() - 0.5);
        number("--octave", acc::symbols::octave, 1, 7, true);
        number("--velocity", acc::symbols::velocity, 0, 127, true);
        number("--phrase-end", acc::symbols::phrase_end_bars, 0.5, 16);
    }

private:
    struct Choice {
        std::string_view name;
        float value;
    };

    engine::PluginEntry& entry(std::string_view option) {
        engine::PluginEntry* accompanist = first_plugin(session_, acc::uris::plugin);
        if (!accompanist)
            throw UsageError("render: " + std::string(option) + ": the session has no accompanist");
        return *accompanist;
    }
    void set(std::string_view option, const char* symbol, float value) {
        entry(option).controls[symbol] = value;
    }
    void number(std::string_view option, const char* symbol, double low, double high,
                bool whole = false) {
        if (!args_.has(option))
            return;
        const double v = args_.number_or(option, low, low, high);
        if (whole && v != std::floor(v))
            throw UsageError(std::string(option) + ": a whole number, not " + *args_.value(option));
        set(option, symbol, static_cast<float>(v));
    }
    void choice(std::string_view option, const char* symbol, std::initializer_list<Choice> named) {
        const auto given = args_.value(option);
        if (!given)
            return;
        std::string names;
        for (const Choice& c : named) {
            if (*given == c.name)
                return set(option, symbol, c.value);
            names += (names.empty() ? "" : ", ") + std::string(c.name);
        }
        throw UsageError(std::string(option) + ": " + names + ", not '" + *given + "'");
    }
    static float key_value(const std::string& name) {
        if (name == "auto")
            return acc::keys::auto_key;
        const auto key = music::key_from_name(name);
        if (!key)
            throw UsageError("--key: '" + name + "' is not a key (C, G, F#m, Bb ... or auto)");
        return static_cast<float>(accompany::key_code(key));
    }
    double beats_per_bar() {
        const auto& controls = entry("--pickup").controls;
        const auto it = controls.find(acc::symbols::beats_per_bar);
        return it == controls.end() ? 4.0 : it->second;
    }

    const Args& args_;
    engine::Session& session_;
};

/// The player's humanization from the command line (the session's where not given).
void set_player(const Args& args, engine::PlayerSettings& player) {
    player.drift = args.number_or("--drift", player.drift, 0.0, 0.5);
    player.drift_period_bars =
        args.number_or("--drift-period", player.drift_period_bars, 0.5, 1000);
    player.accelerate_at_bar =
        args.number_or("--accelerate-at", player.accelerate_at_bar, 0.0, 100000);
    player.accelerate_by = args.number_or("--accelerate-by", player.accelerate_by, -0.5, 1.0);
    player.jitter = args.number_or("--jitter", player.jitter, 0.0, 0.2);
    player.seed =
        static_cast<std::uint32_t>(args.number_or("--seed", player.seed, 0, 4294967295.0));
}

/// The session without its robot plugins: no arm, the chords heard and measured.
void leave_out_arm(engine::Session& session) {
    std::erase_if(session.plugins,
                  [](const engine::PluginEntry& p) { return p.uri == rob::uris::plugin; });
}

engine::OfflineOptions host_options(const Args& args, std::filesystem::path base_dir) {
    engine::OfflineOptions options;
    options.base_dir = std::move(base_dir);
    options.sample_rate = args.number_or("--sample-rate", 48000, 8000, 192000);
    options.block_length = static_cast<std::uint32_t>(args.number_or("--period", 256, 16, 8192));
    options.say = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
    return options;
}

/// The accompanist's decisions, a line a bar.
void print_decisions(const engine::RecordedTake& take) {
    if (take.accompanist_bars.empty())
        return;
    std::printf(" bar  chord  CK  model      BPM  bar line (s)\n");
    for (const auto& d : take.accompanist_bars) {
        const bool known = d.played && d.chord >= 0 && d.chord < music::kChordCount;
        const std::string chord =
            known ? std::string(music::name(music::kAllChords[static_cast<std::size_t>(d.chord)]))
                  : std::string("rest");
        std::printf(" %3lld  %-5s  %2d  %-8s %5.1f  %8.3f\n", static_cast<long long>(d.number),
                    chord.c_str(), d.played ? d.strokes : 0, d.used_lstm ? "lstm" : "template",
                    d.tempo, static_cast<double>(d.frame + d.line_offset) / take.sample_rate);
    }
}

/// The meter's time gaps over the bars it measured.
void print_meter(const engine::RecordedTake& take) {
    int measured = 0;
    double sum = 0.0, worst = 0.0;
    for (const auto& bar : take.meter_bars)
        if (bar.time_gap) {
            ++measured;
            sum += std::abs(*bar.time_gap);
            worst = std::max(worst, std::abs(*bar.time_gap));
        }
    if (measured > 0)
        std::printf("meter: %d bars measured, mean |TG| %.1f ms, max |TG| %.1f ms\n", measured,
                    1000.0 * sum / measured, 1000.0 * worst);
}

int render(std::span<char* const> argv) {
    const Args args(
        argv,
        {"-o",
         "--output",
         "--session",
         "--tempo",
         "--beats-per-bar",
         "--key",
         "--model",
         "--strokes",
         "--harmony",
         "--downbeat-window",
         "--pickup",
         "--octave",
         "--velocity",
         "--phrase-end",
         "--drift",
         "--drift-period",
         "--accelerate-at",
         "--accelerate-by",
         "--jitter",
         "--seed",
         "--period",
         "--sample-rate",
         "--tail",
         "--lead",
         "--model-file",
         "--melody-track"},
        {"--demo", "--no-arm", "--no-wav", "--anticipate", "--cue-track", "--help", "-h"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    refuse_retired(args);
    const auto output = args.value("-o") ? args.value("-o") : args.value("--output");
    if (!output)
        throw UsageError("render needs -o DIR\n\n" + std::string(kUsage));
    if (args.positional().size() > 1)
        throw UsageError("render takes at most one melody file\n\n" + std::string(kUsage));

    std::filesystem::path base_dir;
    engine::Session session = chosen_session(args, base_dir);
    AccompanistControls(args, session).apply();
    set_player(args, session.player);
    if (args.has("--no-arm"))
        leave_out_arm(session);
    const engine::OfflineOptions options = host_options(args, base_dir);
    const double tail = args.number_or("--tail", 4.0, 0.0, 60.0);

    const auto began = std::chrono::steady_clock::now();
    engine::OfflineRehearsal rehearsal(session, options);
    engine::RecordedTake take = rehearsal.play(tail);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    if (args.has("--no-wav"))
        take.soundfont.clear();
    const double played = static_cast<double>(rehearsal.graph().clock()) / options.sample_rate;
    print_decisions(take);
    std::printf("played %.1f s in %.2f s (%.0f times real time), %zu melody notes, %zu partner "
                "notes\n",
                played, took, played / std::max(took, 1e-9), take.melody.size(),
                take.chords.size());
    print_meter(take);
    const engine::TakeFiles files = engine::write_take(take, *output);
    std::printf("wrote %s, %s%s%s\n", files.midi.string().c_str(), files.json.string().c_str(),
                files.wav.empty() ? "" : ", ", files.wav.string().c_str());
    return 0;
}

const Registration registration{
    {"render", "play a session through the plugin chain offline: the take as MIDI, JSON, WAV",
     render}};

} // namespace

} // namespace duet::cli
