// duet-cli render: accompany a melody offline and write the take as MIDI and WAV.
#include "accompany/engine.hpp"
#include "accompany/humanize.hpp"
#include "accompany/offline.hpp"
#include "args.hpp"
#include "audio/wav_file.hpp"
#include "command.hpp"
#include "engine/demo.hpp"
#include "engine/offline_rehearsal.hpp"
#include "engine/take.hpp"
#include "metrics/analysis.hpp"
#include "midi/midi_file.hpp"
#include "model/lstm_chord_model.hpp"
#include "music/chord.hpp"
#include "music/tokenizer.hpp"
#include "paths/paths.hpp"
#include "score/melody_file.hpp"
#include "synth/offline_render.hpp"
#include "synth/soundfont.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace duet::cli {

namespace {

constexpr const char* kUsage = R"(usage: duet-cli render --session SESSION [MELODY] -o DIR [options]
       duet-cli render --demo [MELODY] -o DIR [options]
       duet-cli render MELODY -o OUT [options]

With --session: plays the session (a file the window or `duet --save-session` wrote: its plugins,
their settings and state, its connections, its player) through the same LV2 plugins the live
rehearsal runs, hosted offline: period by period on a simulated clock, faster than real time, the
robot's arm simulated on that clock. MELODY, when given, replaces the session's melody. Writes the
take as a live rehearsal does: DIR/take.mid (melody and what the human hears: the chords, or the
arm's keys), DIR/take.json (strokes, the analysis, the meter's readings and per-bar messages) and
DIR/take.wav (the session's synth soundfont).

--demo plays the demo session (`duet --demo`'s) the same way.

session options:
  --session FILE          the session to play
  --demo                  the demo session instead
  -o, --output DIR        the take's folder (required)
  --period FRAMES         frames a period (default 256)
  --sample-rate HZ        (default 48000)
  --tail S                s run on after the melody's last note (default 4)
  --no-wav                write MIDI and JSON only

Without --session:

Accompanies MELODY (a Standard MIDI File, or a Duet score text .txt) with the same engine the live
plugin runs, fed from a simulated clock period by period, and writes OUT.mid (melody and
accompaniment tracks), OUT.wav (FluidSynth, General MIDI soundfont) and OUT.json (per bar: chord,
probabilities, strokes and their times, tempo; and the time gaps between the chords' downbeats and
the human's).

options:
  -o, --output OUT        output path without extension (required)
  --melody-track NAME     the track holding the melody (default: one named "melody", else the
                          first track with notes)
accompanist:
  --model NAME            lstm (default) or template
  --model-file FILE       the LSTM model (default: $DUET_MODEL, else the shipped one)
  --tempo BPM             tempo prior (default: the melody's tempo)
  --beats-per-bar N       meter (default 4)
  --lead S                the cue precedes the chord by S seconds (default 0)
  --anticipate            decide lead before the bar line (cues on time, chords on the bar line);
                          without it the decision is at the bar line and the chord sounds lead late
  --key KEY               the melody's key, e.g. C, G, F#m, or auto (default C)
  --strokes N             paper (default: D from the pitch variation), 1, 2 or 4
  --harmony MODE          listen (default: each stroke re-chosen from the bar heard so far, a
                          clash corrected) or bar (the paper: the bar-line chord on every stroke)
  --downbeat-window S     the downbeat stroke may wait S seconds (0..0.04) for the human's
                          downbeat note (default 0)
  --pickup BEATS          the melody begins BEATS before bar 1 (an anacrusis, in half beats),
                          or auto: found from the first bars' long notes (default 0)
  --octave N              octave of the chords' root, MIDI numbering (default 3: C3 = 48)
  --velocity N            chord velocity 1..127, or 0 to follow the melody (default 80)
  --phrase-end BARS       a silence this long ends the phrase (default 2)
  --period FRAMES         engine period (default 64)
  --cue-track             also write the cue stream as a track "Cue"
simulated human:
  --drift F               tempo swings by +-F (0.2: 20 %) ...
  --drift-period BARS     ... over a sine of BARS bars (default 8)
  --accelerate-at BAR     from bar BAR on the melody is suddenly ...
  --accelerate-by F       ... F faster (0.2: 20 %)
  --jitter S              Gaussian onset jitter, sd in seconds
  --seed N                jitter seed (default 1)
output:
  --sample-rate HZ        engine and WAV sample rate (default 48000)
  --no-wav                write MIDI and JSON only
)";

using json = nlohmann::ordered_json;

using score::Melody;

std::filesystem::path default_model_file() {
    if (const char* env = std::getenv("DUET_MODEL"); env && *env)
        return env;
    return paths::resource_path("models/chord-lstm.duetlstm");
}

accompany::Settings settings_from(const Args& args, double melody_bpm) {
    accompany::Settings s;
    s.tempo_bpm = args.number_or("--tempo", melody_bpm, 30, 300);
    s.beats_per_bar = static_cast<int>(args.number_or("--beats-per-bar", 4, 1, 12));
    s.lead = args.number_or("--lead", 0.0, 0.0, 1.0);
    s.decision = args.has("--anticipate") ? accompany::DecisionMode::anticipate
                                          : accompany::DecisionMode::at_bar_line;
    const std::string key = args.value_or("--key", "C");
    if (key == "auto") {
        s.key.reset();
    } else {
        s.key = music::key_from_name(key);
        if (!s.key)
            throw UsageError("--key: '" + key + "' is not a key (C, G, F#m, Bb ... or auto)");
    }
    const std::string model = args.value_or("--model", "lstm");
    if (model != "lstm" && model != "template")
        throw UsageError("--model: lstm or template, not '" + model + "'");
    s.model =
        model == "lstm" ? accompany::ModelChoice::lstm : accompany::ModelChoice::template_baseline;
    const std::string strokes = args.value_or("--strokes", "paper");
    if (strokes == "paper")
        s.strokes = 0;
    else if (strokes == "1" || strokes == "2" || strokes == "4")
        s.strokes = std::stoi(strokes);
    else
        throw UsageError("--strokes: paper, 1, 2 or 4, not '" + strokes + "'");
    const std::string harmony = args.value_or("--harmony", "listen");
    if (harmony != "listen" && harmony != "bar")
        throw UsageError("--harmony: listen or bar, not '" + harmony + "'");
    s.harmony = harmony == "listen" ? accompany::Harmony::listen : accompany::Harmony::bar;
    s.downbeat_window = args.number_or("--downbeat-window", 0.0, 0.0, 0.04);
    if (args.value_or("--pickup", "0") == "auto")
        s.pickup_beats = -1.0;
    else
        s.pickup_beats = args.number_or("--pickup", 0.0, 0.0, s.beats_per_bar - 0.5);
    s.octave = static_cast<int>(args.number_or("--octave", 3, 1, 7));
    s.velocity = static_cast<int>(args.number_or("--velocity", 80, 0, 127));
    s.phrase_end_bars = args.number_or("--phrase-end", 2, 0.5, 16);
    return s;
}

accompany::HumanizeOptions humanize_from(const Args& args, double bpm, int beats_per_bar) {
    accompany::HumanizeOptions h;
    h.bpm = bpm;
    h.beats_per_bar = beats_per_bar;
    h.drift = args.number_or("--drift", 0.0, 0.0, 0.5);
    h.drift_period_bars = args.number_or("--drift-period", 8.0, 0.5, 1000);
    h.accelerate_at_bar = args.number_or("--accelerate-at", 0.0, 0.0, 100000);
    h.accelerate_by = args.number_or("--accelerate-by", 0.0, -0.5, 1.0);
    h.jitter = args.number_or("--jitter", 0.0, 0.0, 0.2);
    h.seed = static_cast<std::uint32_t>(args.number_or("--seed", 1, 0, 4294967295.0));
    return h;
}

json probabilities_json(const model::ChordProbabilities& p) {
    json out = json::object();
    for (const music::Chord c : music::kAllChords)
        out[std::string(music::name(c))] = p[static_cast<std::size_t>(music::index(c))];
    return out;
}

/// A stroke that sounded: its onset (the first note-on of a distinct frame), s, and its keys.
struct Struck {
    double time = 0.0;
    std::vector<int> keys;
    /// The chord they make in C, the model's key, from `key` (none: not one of the seven).
    std::optional<music::Chord> chord(const music::Key& key) const {
        if (keys.size() != 3)
            return std::nullopt;
        const int shift = key.shift_to_c();
        return music::chord_from_pitch_classes(keys[0] + shift, keys[1] + shift, keys[2] + shift);
    }
};

std::vector<Struck> struck_chords(const std::vector<midi::Note>& chords) {
    std::vector<Struck> out;
    for (const auto& n : chords) {
        if (out.empty() || n.on > out.back().time + 1e-9)
            out.push_back({n.on, {}});
        out.back().keys.push_back(n.pitch);
    }
    return out;
}

int render_session(const Args& args) {
    const auto output = args.value("-o") ? args.value("-o") : args.value("--output");
    if (!output)
        throw UsageError("render needs -o DIR\n\n" + std::string(kUsage));
    if (args.positional().size() > 1)
        throw UsageError("render --session takes at most one melody file\n\n" +
                         std::string(kUsage));
    engine::Session session;
    engine::OfflineOptions options;
    if (args.has("--demo")) {
        session = engine::demo_session(engine::default_demo_melody());
    } else {
        const std::filesystem::path session_file = *args.value("--session");
        session = engine::Session::load(session_file);
        options.base_dir = session_file.parent_path();
    }
    if (!args.positional().empty()) {
        session.player.enabled = true;
        session.player.melody = std::filesystem::absolute(args.positional().front()).string();
    }
    options.sample_rate = args.number_or("--sample-rate", 48000, 8000, 192000);
    options.block_length = static_cast<std::uint32_t>(args.number_or("--period", 256, 16, 8192));
    options.say = [](const std::string& line) { std::printf("%s\n", line.c_str()); };
    const double tail = args.number_or("--tail", 4.0, 0.0, 60.0);

    const auto began = std::chrono::steady_clock::now();
    engine::OfflineRehearsal rehearsal(session, options);
    engine::RecordedTake take = rehearsal.play(tail);
    const double took =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - began).count();
    if (args.has("--no-wav"))
        take.soundfont.clear();
    const double played = static_cast<double>(rehearsal.graph().clock()) / options.sample_rate;
    std::printf("played %.1f s in %.2f s (%.0f times real time), %zu melody notes, %zu partner "
                "notes\n",
                played, took, played / std::max(took, 1e-9), take.melody.size(),
                take.chords.size());
    int measured = 0;
    double sum = 0.0;
    for (const auto& bar : take.meter_bars)
        if (bar.time_gap) {
            ++measured;
            sum += std::abs(*bar.time_gap);
        }
    if (measured > 0)
        std::printf("meter: %d bars measured, mean |TG| %.1f ms\n", measured,
                    1000.0 * sum / measured);
    const engine::TakeFiles files = engine::write_take(take, *output);
    std::printf("wrote %s, %s%s%s\n", files.midi.string().c_str(), files.json.string().c_str(),
                files.wav.empty() ? "" : ", ", files.wav.string().c_str());
    return 0;
}

int render(std::span<char* const> argv) {
    const Args args(argv,
                    {"-o",
                     "--output",
                     "--melody-track",
                     "--octave",
                     "--velocity",
                     "--sample-rate",
                     "--model",
                     "--model-file",
                     "--tempo",
                     "--beats-per-bar",
                     "--lead",
                     "--key",
                     "--strokes",
                     "--harmony",
                     "--downbeat-window",
                     "--pickup",
                     "--phrase-end",
                     "--period",
                     "--drift",
                     "--drift-period",
                     "--accelerate-at",
                     "--accelerate-by",
                     "--jitter",
                     "--seed",
                     "--session",
                     "--tail"},
                    {"--no-wav", "--anticipate", "--cue-track", "--demo", "--help", "-h"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    if (args.has("--session") || args.has("--demo"))
        return render_session(args);
    if (args.positional().size() != 1)
        throw UsageError("render takes one melody file\n\n" + std::string(kUsage));
    const auto output = args.value("-o") ? args.value("-o") : args.value("--output");
    if (!output)
        throw UsageError("render needs -o OUT\n\n" + std::string(kUsage));

    const std::filesystem::path input = args.positional().front();
    const Melody melody = score::load_melody(input, args.value("--melody-track"));
    const accompany::Settings settings = settings_from(args, melody.bpm);
    const int sample_rate = static_cast<int>(args.number_or("--sample-rate", 48000, 8000, 192000));
    const auto period = static_cast<std::uint32_t>(args.number_or("--period", 64, 16, 8192));

    // The human: the melody from t = 0.5 s, bent by the drift and jitter asked for.
    std::vector<midi::Note> written = melody.notes;
    const double first = written.front().on;
    for (auto& n : written) {
        n.on += 0.5 - first;
        n.off += 0.5 - first;
        n.channel = 0;
    }
    const std::vector<midi::Note> human =
        accompany::humanize(written, humanize_from(args, melody.bpm, settings.beats_per_bar));

    std::unique_ptr<model::LstmChordModel> lstm;
    if (settings.model == accompany::ModelChoice::lstm) {
        const std::filesystem::path file = args.value("--model-file")
                                               ? std::filesystem::path(*args.value("--model-file"))
                                               : default_model_file();
        lstm = std::make_unique<model::LstmChordModel>(model::LstmChordModel::load(file));
        std::printf("model: %s\n", file.string().c_str());
    } else {
        std::printf("model: template baseline\n");
    }
    accompany::Engine engine(sample_rate, settings, lstm.get());
    const auto run =
        accompany::run_offline(engine, accompany::to_messages(human, sample_rate), period);
    const std::vector<midi::Note> chords = accompany::to_notes(run.chords, sample_rate);
    const std::vector<midi::Note> cues = accompany::to_notes(run.cues, sample_rate);

    std::printf("%s: %zu notes, %.1f BPM, key %s, %s, lead %.3f s\n", input.string().c_str(),
                melody.notes.size(), melody.bpm,
                settings.key ? settings.key->name().c_str() : "auto",
                std::string(accompany::name(settings.decision)).c_str(), settings.lead);
    std::printf(" bar  melody tokens (previous bar)             tau  CK  chord   BPM\n");

    // Per bar, with the strokes that actually sounded between its bar line and the next (the
    // chords listening re-chose, and its corrections, among them).
    const std::vector<Struck> struck = struck_chords(chords);
    json bars = json::array();
    std::vector<double> bar_lines = {human.front().on};
    for (std::size_t i = 0; i < run.reports.size(); ++i) {
        const auto& r = run.reports[i];
        const double line = static_cast<double>(r.bar_line) / sample_rate;
        const double next_line =
            i + 1 < run.reports.size()
                ? static_cast<double>(run.reports[i + 1].bar_line) / sample_rate
                : std::numeric_limits<double>::infinity();
        bar_lines.push_back(line);
        json strokes = json::array();
        json struck_in_bar = json::array();
        // A stroke within 50 ms before its bar line (the human's early downbeat) belongs to it.
        for (const Struck& k : struck)
            if (k.time >= line - 0.05 && k.time < next_line - 0.05) {
                strokes.push_back(k.time);
                const auto chord = k.chord(r.key);
                struck_in_bar.push_back(
                    {{"time", k.time},
                     {"chord", chord ? json(std::string(music::name(*chord))) : json(nullptr)}});
            }
        json tokens = json::array();
        std::string shown;
        for (const auto t : r.tokens) {
            tokens.push_back(t);
            shown += (t == 0 ? std::string(" .") : (t < 10 ? " " : "") + std::to_string(t));
        }
        const std::string chord_name =
            r.played ? std::string(music::name(r.chord)) : std::string("rest");
        std::printf(" %3d %s  %3d  %2d  %-6s %5.1f\n", r.bar, shown.c_str(), r.pitch_variation,
                    r.played ? r.strokes : 0, chord_name.c_str(), r.bpm);
        bars.push_back(
            {{"bar", r.bar},
             {"played", r.played},
             {"chord", r.played ? json(std::string(music::name(r.chord))) : json(nullptr)},
             {"keys", {r.keys[0], r.keys[1], r.keys[2]}},
             {"key", r.key.name()},
             {"probabilities", probabilities_json(r.probabilities)},
             {"model", r.used_lstm ? "lstm" : "template"},
             {"pitch_variation", r.pitch_variation},
             {"strokes", r.played ? r.strokes : 0},
             {"stroke_times", strokes},
             {"struck", struck_in_bar},
             {"velocity", r.velocity},
             {"bpm", r.bpm},
             {"bar_line", static_cast<double>(r.bar_line) / sample_rate},
             {"decided", static_cast<double>(r.decided) / sample_rate},
             {"steps_heard", r.steps_seen},
             {"previous_bar_tokens", tokens}});
    }

    // How well the chords' downbeats meet the human's, by the meter's own definitions, on the
    // bar lines the engine predicted.
    metrics::AnalysisOptions options;
    options.analyzer.grid = metrics::BarGrid::from_lines(bar_lines);
    // Within 0.4 beat of the bar line: an eighth note before the bar is not its downbeat.
    options.analyzer.heavy_beat_tolerance = 0.4 * 60.0 / settings.tempo_bpm;
    const metrics::TakeAnalysis analysis = metrics::analyze_take(human, chords, options);
    double sum = 0.0, worst = 0.0;
    int measured = 0;
    for (const auto& bar : analysis.bars)
        if (bar.time_gap) {
            sum += std::abs(bar.time_gap.value());
            worst = std::max(worst, std::abs(bar.time_gap.value()));
            ++measured;
        }
    json timing = {{"bars_measured", measured},
                   {"mean_abs_time_gap", measured > 0 ? json(sum / measured) : json(nullptr)},
                   {"max_abs_time_gap", measured > 0 ? json(worst) : json(nullptr)},
                   {"definition", "t_human - t_chords at each bar's heavy beat (first keystroke "
                                  "within 0.4 beat of the engine's bar line)"}};
    if (measured > 0)
        std::printf("time gaps: mean |TG| %.1f ms, max |TG| %.1f ms over %d bars\n",
                    1000.0 * sum / measured, 1000.0 * worst, measured);

    midi::Sequence take;
    take.tempo_map = {{0.0, melody.bpm}};
    take.tracks.push_back({"Melody", human, 0});
    take.tracks.push_back({"Accompaniment", chords, 0});
    if (args.has("--cue-track"))
        take.tracks.push_back({"Cue", cues, 0});

    const std::filesystem::path out(*output);
    if (out.has_parent_path())
        std::filesystem::create_directories(out.parent_path());
    const auto mid_path = std::filesystem::path(out.string() + ".mid");
    midi::write_file(mid_path, take, melody.bpm);
    std::printf("wrote %s\n", mid_path.string().c_str());

    const json document = {
        {"source", input.string()},
        {"settings",
         {{"model", std::string(accompany::name(settings.model))},
          {"tempo_prior", settings.tempo_bpm},
          {"beats_per_bar", settings.beats_per_bar},
          {"lead", settings.lead},
          {"decision", std::string(accompany::name(settings.decision))},
          {"key", settings.key ? json(settings.key->name()) : json("auto")},
          {"octave", settings.octave},
          {"velocity", settings.velocity},
          {"strokes", settings.strokes == 0 ? json("paper") : json(settings.strokes)},
          {"harmony", std::string(accompany::name(settings.harmony))},
          {"downbeat_window", settings.downbeat_window},
          {"pickup_beats", settings.pickup_beats},
          {"phrase_end_bars", settings.phrase_end_bars},
          {"sample_rate", sample_rate},
          {"period", period}}},
        {"timing", timing},
        {"bars", bars}};
    const auto json_path = std::filesystem::path(out.string() + ".json");
    std::ofstream(json_path) << document.dump(2) << "\n";
    std::printf("wrote %s\n", json_path.string().c_str());

    if (!args.has("--no-wav")) {
        const auto soundfont = synth::find_soundfont();
        if (!soundfont)
            throw std::runtime_error("no General MIDI soundfont found (install fluid-soundfont-gm "
                                     "or set DUET_SOUNDFONT)");
        const auto samples = synth::render_offline(take, *soundfont, sample_rate);
        const auto wav_path = std::filesystem::path(out.string() + ".wav");
        audio::write_wav(wav_path, samples, 2, sample_rate);
        std::printf("wrote %s (%.1f s, %d Hz, soundfont %s)\n", wav_path.string().c_str(),
                    static_cast<double>(samples.size()) / 2.0 / sample_rate, sample_rate,
                    soundfont->filename().string().c_str());
    }
    return 0;
}

const Registration registration{{"render", "accompany a melody offline: MIDI and WAV", render}};

} // namespace

} // namespace duet::cli
