// duet-cli judge: how the chords that sound fit the melody they sound under, on held-out POP909
// songs played through the accompaniment engine, beside the references, in one table.
#include "accompany/settings.hpp"
#include "args.hpp"
#include "command.hpp"
#include "data/pop909.hpp"
#include "data/split.hpp"
#include "judge/fit.hpp"
#include "judge/frames.hpp"
#include "judge/references.hpp"
#include "judge/render.hpp"
#include "judge/score_song.hpp"
#include "model/lstm_chord_model.hpp"
#include "paths/paths.hpp"
#include "pop909_args.hpp"
#include "report_block.hpp"
#include "robot/keyboard.hpp"
#include "robot/keyboard_file.hpp"
#include "robot/kinematics.hpp"
#include "robot/robot_model.hpp"
#include "robot/take_simulation.hpp"
#include "score/score.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

namespace duet::cli {

namespace {

constexpr const char* kUsage =
    R"(usage: duet-cli judge --pop909 DIR [options] -o REPORT.md [SCORE.txt ...]

Plays the held-out POP909 songs (split by song, seed 909) into the accompaniment engine with the
default session's accompanist settings, from a simulated clock period by period, and scores every
melody sixteenth against the chord sounding at that moment: note-in-chord, strict accuracy against
the annotated chord, CTnCTR and PCS (Yeh et al. 2021), chord changes per bar and the chord
histogram's entropy. The same scorer runs the references (the annotated chords, always the tonic,
the majority class, the template on the previous bar, the previous bar's chord, the template on
the bar itself, an HMM forward filter and its smoother). Songs are cut into phrases of 4-beat
bars that begin on a downbeat carrying a melody note; a song's phrases are played in order into
one engine, as a pianist plays a song through. Each SCORE.txt (a score text with `chords` lines, as the bundled
melodies have) is judged the same way in a second table, against the chords written there.

  --pop909 DIR          the data set (required)
  --songs N             load only songs 1..N (the split is made over those)
  --part NAME           test (default) or validation: the songs scored
  --limit K             score only the first K songs of that part
  --model FILE          the LSTM (default: $DUET_MODEL, else the shipped one)
  --robot-lead S        the robot's required lead (default: measured from the simulated UR5 at
                        the robot plugin's default settings)
  --evidence-weight W   the listening chooser's tuning (see core/accompany/chord_chooser.hpp)
  --model-weight B
  --recall-weight G
  --hold-weight H
  --change-cost M
  --song-prior N
  --song-from S
  --song-horizon S
  --credible-share R
  --consonance-weight L
  --recall-chord-weight W
  --forecast-steps K
  --harmony-model       print the harmony model learnt from the training songs (as the C++
                        initialiser of accompany::HarmonyModel::pop909()) and stop
  --summary-into FILE   also replace the judge's table at the top of FILE (a model report)
  --json FILE           the figures as JSON
  -o, --output FILE     the report to write (required)
)";

using json = nlohmann::ordered_json;

std::filesystem::path default_model_file() {
    if (const char* env = std::getenv("DUET_MODEL"); env && *env)
        return env;
    return paths::resource_path("models/chord-lstm.duetlstm");
}

/// The cue lead the robot plugin reports at its defaults (125 Hz, the default servo settings).
double measured_robot_lead() {
    const robot::RobotModel model =
        robot::RobotModel::from_file(paths::resource_path("robot/ur5.urdf"));
    robot::Kinematics kinematics(model);
    const robot::Keyboard keyboard(robot::KeyboardCalibration{}, kinematics);
    robot::ControllerSettings settings;
    settings.period = 0.008;
    return robot::simulate_take(model, keyboard, {}, settings).required_lead;
}

/// One row of the table: a predictor and its scores, song by song.
struct Row {
    std::string name;
    std::string kind; ///< "engine", "reference (causal)", "reference (sees the future)"
    std::vector<judge::FitTally> songs;
    std::vector<double> gaps; ///< engine rows: downbeat stroke onset - downbeat, s
    std::size_t strokes = 0, corrections = 0;
};

struct EngineRow {
    std::string name;
    judge::RenderSettings settings;
};

std::string fixed(double v, int digits) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(digits) << v;
    return s.str();
}

double mean_abs(const std::vector<double>& v) {
    if (v.empty())
        return 0.0;
    double sum = 0.0;
    for (const double x : v)
        sum += std::abs(x);
    return sum / double(v.size());
}

std::string table(const std::vector<Row>& rows, const judge::Fit& labels) {
    std::ostringstream out;
    out << "| predictor | kind | note-in-chord | strict % | CTnCTR | PCS | changes / bar | CHE | "
           "coverage | downbeat |gap| ms |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const Row& row : rows) {
        const judge::Fit f = judge::mean_fit(row.songs);
        out << "| " << row.name << " | " << row.kind << " | " << fixed(f.note_in_chord, 3) << " | "
            << fixed(100.0 * f.strict, 1) << " | " << fixed(f.ctnctr, 3) << " | " << fixed(f.pcs, 3)
            << " | " << fixed(f.change_rate, 2);
        if (row.name.rfind("annotated", 0) != 0 && labels.change_rate > 0.0)
            out << " (" << (f.change_rate >= labels.change_rate ? "+" : "")
                << fixed(100.0 * (f.change_rate / labels.change_rate - 1.0), 0) << " %)";
        out << " | " << fixed(f.entropy, 2) << " | " << fixed(f.coverage, 3) << " | "
            << (row.kind == "engine" ? fixed(1000.0 * mean_abs(row.gaps), 1) : std::string("–"))
            << " |\n";
    }
    return out.str();
}

json fit_json(const judge::Fit& f) {
    return {{"note_in_chord", f.note_in_chord},
            {"strict", f.strict},
            {"ctnctr", f.ctnctr},
            {"pcs", f.pcs},
            {"change_rate", f.change_rate},
            {"entropy", f.entropy},
            {"coverage", f.coverage}};
}

/// The model as the initialiser in core/accompany/harmony_model.cpp, six significant digits.
void print_harmony_model(const accompany::HarmonyModel& m) {
    const auto number = [](double v) {
        std::ostringstream s;
        s << std::setprecision(6) << v;
        std::string t = s.str();
        if (t.find_first_of(".e") == std::string::npos)
            t += ".0";
        return t;
    };
    std::printf("{");
    for (std::size_t i = 0; i < m.change_at.size(); ++i)
        std::printf("%s%s", i ? ", " : "", number(m.change_at[i]).c_str());
    std::printf("},\n{{");
    for (std::size_t r = 0; r < m.after.size(); ++r) {
        std::printf("%s{", r ? ",\n  " : "");
        for (std::size_t c = 0; c < m.after[r].size(); ++c)
            std::printf("%s%s", c ? ", " : "", number(m.after[r][c]).c_str());
        std::printf("}");
    }
    std::printf("}},\n%s\n", number(m.chord_tone_share).c_str());
}

/// The rows of one corpus, and how much of it was played.
struct Corpus {
    std::vector<Row> rows;
    std::size_t phrases = 0, bars = 0;
};

/// Every engine row and reference on `songs`, song by song.
Corpus judge_corpus(std::span<const data::Song* const> songs, std::span<const EngineRow> engines,
                    const judge::HarmonyStatistics& statistics, model::ChordModel* lstm) {
    Corpus corpus;
    std::vector<Row>& rows = corpus.rows;
    for (const EngineRow& e : engines)
        rows.push_back({e.name, "engine", {}, {}, 0, 0});
    for (const judge::Reference r : judge::kReferences)
        rows.push_back(
            {std::string(judge::name(r)),
             judge::sees_future(r) ? "reference (sees the future)" : "reference (causal)",
             {},
             {},
             0,
             0});
    for (const data::Song* song : songs) {
        for (Row& row : rows)
            row.songs.emplace_back();
        const std::vector<judge::Phrase> phrases = judge::phrases(*song);
        std::vector<std::vector<judge::Frame>> frames;
        for (const judge::Phrase& phrase : phrases) {
            ++corpus.phrases;
            corpus.bars += phrase.bars() - 1;
            frames.push_back(judge::phrase_frames(*song, phrase));
        }
        std::size_t r = 0;
        for (const EngineRow& e : engines) {
            const std::vector<judge::PhraseRender> played =
                judge::render_song(*song, phrases, frames, lstm, e.settings);
            for (std::size_t p = 0; p < phrases.size(); ++p) {
                judge::score(frames[p], played[p].chords, rows[r].songs.back());
                rows[r].gaps.insert(rows[r].gaps.end(), played[p].downbeat_gaps.begin(),
                                    played[p].downbeat_gaps.end());
                rows[r].strokes += played[p].strokes;
                rows[r].corrections += played[p].corrections;
            }
            ++r;
        }
        for (const judge::Reference ref : judge::kReferences) {
            for (std::size_t p = 0; p < phrases.size(); ++p)
                judge::score(frames[p],
                             judge::reference_chords(ref, *song, phrases[p], frames[p], statistics),
                             rows[r].songs.back());
            ++r;
        }
        std::fprintf(stderr, "judged %s\n", song->folder.filename().string().c_str());
    }
    return corpus;
}

int judge_accompaniment(std::span<char* const> argv) {
    const Args args(argv,
                    {"--pop909",
                     "--songs",
                     "--part",
                     "--limit",
                     "--model",
                     "--robot-lead",
                     "--evidence-weight",
                     "--model-weight",
                     "--recall-weight",
                     "--hold-weight",
                     "--change-cost",
                     "--song-prior",
                     "--song-from",
                     "--song-horizon",
                     "--credible-share",
                     "--consonance-weight",
                     "--recall-chord-weight",
                     "--forecast-steps",
                     "--summary-into",
                     "--json",
                     "-o",
                     "--output"},
                    {"--help", "-h", "--harmony-model"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    const auto root = args.value("--pop909");
    auto output = args.value("-o");
    if (!output)
        output = args.value("--output");
    if (!root || (!output && !args.has("--harmony-model")))
        throw UsageError("judge needs --pop909 DIR and -o REPORT.md");
    const std::string part = args.value_or("--part", "test");
    if (part != "test" && part != "validation")
        throw UsageError("--part: test or validation, not '" + part + "'");

    const data::Pop909 set = data::load_pop909(*root, pop909_options(args));
    // The song split of the model report: one example per song stands for the song.
    std::vector<data::Example> per_song(set.songs.size());
    for (std::size_t i = 0; i < set.songs.size(); ++i)
        per_song[i].song_id = set.songs[i].id;
    const data::Split split = data::split_by_song(per_song);
    std::vector<data::Song> training;
    for (const std::size_t i : split.train)
        training.push_back(set.songs[i]);
    std::vector<std::size_t> scored = part == "test" ? split.test : split.validation;
    if (args.has("--limit"))
        scored.resize(std::min(scored.size(),
                               static_cast<std::size_t>(args.number_or("--limit", 1, 1, 909))));
    const judge::HarmonyStatistics statistics = judge::learn_harmony(training);
    training.clear();
    if (args.has("--harmony-model")) {
        print_harmony_model(statistics.model);
        return 0;
    }

    std::unique_ptr<model::LstmChordModel> lstm;
    const std::filesystem::path model_file = args.value("--model")
                                                 ? std::filesystem::path(*args.value("--model"))
                                                 : default_model_file();
    lstm = std::make_unique<model::LstmChordModel>(model::LstmChordModel::load(model_file));
    const double robot_lead = args.has("--robot-lead")
                                  ? args.number_or("--robot-lead", 0.3, 0.0, 1.0)
                                  : measured_robot_lead();

    accompany::ChooserTuning tuning;
    tuning.evidence_weight = args.number_or("--evidence-weight", tuning.evidence_weight, 0, 4);
    tuning.model_weight = args.number_or("--model-weight", tuning.model_weight, 0, 4);
    tuning.recall_weight = args.number_or("--recall-weight", tuning.recall_weight, 0, 4);
    tuning.song_prior = args.number_or("--song-prior", tuning.song_prior, 0, 1e6);
    tuning.song_from = args.number_or("--song-from", tuning.song_from, 0, 64);
    tuning.song_horizon = args.number_or("--song-horizon", tuning.song_horizon, 0, 64);
    tuning.hold_weight = args.number_or("--hold-weight", tuning.hold_weight, 0, 1);
    tuning.change_cost = args.number_or("--change-cost", tuning.change_cost, 0, 16);
    tuning.credible_share = args.number_or("--credible-share", tuning.credible_share, 0, 1);
    tuning.consonance_weight =
        args.number_or("--consonance-weight", tuning.consonance_weight, 0, 4);
    tuning.recall_chord_weight =
        args.number_or("--recall-chord-weight", tuning.recall_chord_weight, 1, 1000);
    tuning.forecast_steps = static_cast<int>(
        args.number_or("--forecast-steps", tuning.forecast_steps, 1, 4 * music::kStepsPerBar + 1));

    const auto engine_row = [&](std::string name, auto change) {
        EngineRow row{std::move(name), {}};
        row.settings.tuning = tuning;
        change(row.settings.accompanist);
        return row;
    };
    const std::string lead_ms = fixed(1000.0 * robot_lead, 0) + " ms";
    const std::vector<EngineRow> engines = {
        engine_row("Duet, listening (the default session)", [](accompany::Settings&) {}),
        engine_row("Duet, listening, robot lead " + lead_ms,
                   [&](accompany::Settings& s) {
                       s.lead = robot_lead;
                       s.decision = accompany::DecisionMode::anticipate;
                   }),
        engine_row("Duet, listening, downbeat window 20 ms",
                   [](accompany::Settings& s) { s.downbeat_window = 0.02; }),
        engine_row("Duet, listening, downbeat window 40 ms",
                   [](accompany::Settings& s) { s.downbeat_window = 0.04; }),
        engine_row("Duet, the paper's bar chord",
                   [](accompany::Settings& s) { s.harmony = accompany::Harmony::bar; }),
        engine_row("Duet, the paper's bar chord, robot lead " + lead_ms,
                   [&](accompany::Settings& s) {
                       s.harmony = accompany::Harmony::bar;
                       s.lead = robot_lead;
                       s.decision = accompany::DecisionMode::anticipate;
                   }),
        engine_row(
            "Duet, listening, template model",
            [](accompany::Settings& s) { s.model = accompany::ModelChoice::template_baseline; }),
    };

    std::vector<const data::Song*> pop909_songs;
    for (const std::size_t index : scored)
        pop909_songs.push_back(&set.songs[index]);
    const Corpus pop909 = judge_corpus(pop909_songs, engines, statistics, lstm.get());
    const std::vector<Row>& rows = pop909.rows;
    const std::size_t phrase_count = pop909.phrases, bar_count = pop909.bars;

    // Tunes from outside POP909, with the chords a musician writes.
    std::vector<data::Song> tunes;
    for (const std::string& file : args.positional())
        tunes.push_back(judge::song_from_score(score::read_file(file),
                                               std::filesystem::path(file).stem().string()));
    std::vector<const data::Song*> tune_songs;
    for (const data::Song& tune : tunes)
        tune_songs.push_back(&tune);
    const Corpus outside = judge_corpus(tune_songs, engines, statistics, lstm.get());

    const judge::Fit labels = judge::mean_fit(rows[engines.size()].songs);
    const std::string summary = table(rows, labels);
    std::string outside_table;
    if (!tunes.empty()) {
        std::ostringstream t;
        t << "**Outside POP909:** " << tunes.size() << " tunes (";
        for (std::size_t i = 0; i < tunes.size(); ++i)
            t << (i ? ", " : "") << tunes[i].folder.string();
        t << "), " << outside.phrases << " phrases, " << outside.bars
          << " accompanied bars, against the chords a pianist writes for them (their `chords` "
             "lines):\n\n"
          << table(outside.rows, judge::mean_fit(outside.rows[engines.size()].songs)) << '\n';
        outside_table = t.str();
    }
    std::ostringstream block;
    block << "## What sounds under the melody\n\n"
          << "From `duet-cli judge` (see [harmony-report.md](harmony-report.md) for the "
             "definitions and the command): "
          << scored.size() << " held-out POP909 songs (" << part << " part, split by song), "
          << phrase_count << " phrases, " << bar_count
          << " accompanied bars, every melody sixteenth scored against the chord sounding at "
             "that moment.\n\n"
          << summary << '\n'
          << outside_table;

    std::ostringstream report;
    report << "# Harmony report: what sounds under the melody\n\n"
           << "Generated by `duet-cli judge`; every figure below comes from that one command (see "
              "Reproduction).\n\n"
           << "**Songs.** POP909, " << set.songs.size() << " loaded, split by song 8:1:1 with seed "
           << data::kDefaultSplitSeed << "; scored: the " << part << " part, " << scored.size()
           << " songs. Each song is transposed to C (minor keys to A minor) and stretched to 90 "
              "BPM (the accompanist's default tempo prior), then cut into phrases: runs of 4-beat "
              "bars that begin on a downbeat carrying a melody onset (within 30 ms) and end "
              "before two silent bars or a bar of another length. "
           << phrase_count << " phrases, " << bar_count
           << " accompanied bars. A song's phrases are played in order into one engine, as a "
              "pianist plays the song through (each phrase's first note is beat 1 of bar 1, and "
              "the engine remembers the song's bars from phrase to phrase), at 48 kHz in 64-frame "
              "periods, with the default session's accompanist settings unless the row says "
              "otherwise; the robot's required lead, "
           << lead_ms
           << ", is the robot plugin's at its defaults (125 Hz), measured on the simulated UR5. "
              "The first bar of each phrase has no chord and is not scored.\n\n"
           << "**Frames.** Every sixteenth of a scored bar; its melody pitch class is the "
              "tokenizer's (the note held longest in the step), and the chord is the set of pitch "
              "classes sounding on `chords_out` at the sixteenth's midpoint (for a reference, its "
              "chord there). Figures are means of per-song values.\n\n"
           << "**Metrics** (n_c: melody frames whose pitch class is a tone of the sounding chord; "
              "n_n: the others; frames with a melody rest or with nothing sounding are left "
              "out and coverage says how many melody frames had a chord):\n\n"
           << "- note-in-chord = n_c / (n_c + n_n);\n"
           << "- strict % = frames whose sounding set is exactly the annotated chord / frames "
              "with an annotated chord of the vocabulary;\n"
           << "- CTnCTR = (n_c + n_p) / (n_c + n_n), n_p = the non-chord frames whose next "
              "different melody pitch class in the bar is a chord tone within a whole tone "
              "(distance on the pitch-class circle ≤ 2);\n"
           << "- PCS = the mean over (melody frame, chord tone) pairs of +1 when |pc_m − pc_c| is "
              "0, 3, 4, 7, 8 or 9, 0 when it is 5, −1 otherwise (the reference code's reading, "
              "not folded);\n"
           << "- changes / bar = new non-empty chords unlike the last one, per bar (in brackets: "
              "against the annotated chords' own rate); CHE = −Σ p ln p over the histogram of "
              "sounding chords (the seven triads and one bin for any other set);\n"
           << "- downbeat |gap| = the mean |onset − downbeat| of the stroke within 100 ms of each "
              "downbeat (what a listening window costs).\n\n"
           << summary << '\n'
           << outside_table
           << "**Rows.** *Listening* is `Harmony::listen`, the default "
              "([accompanist.md](accompanist.md), Listening): an HMM over the chords hears every "
              "sixteenth (the chord model's probabilities weigh in at each bar line, and a bar "
              "like one played before brings back what followed it), each stroke strikes the "
              "chord with the highest expected fit for its step, and a clash is corrected on the "
              "next sixteenth when the change pays for itself. *The paper's bar chord* is "
              "`Harmony::bar`: the model's argmax at the bar line on every stroke. *Downbeat "
              "window* rows let the downbeat stroke wait for the human's note (their gap column "
              "is what that costs). The references: the *HMM forward filter* is the chooser's "
              "harmony model alone (no chord model, no memory, no hysteresis; it may change chord "
              "on any sixteenth); the *HMM smoother* is the same model hearing the whole phrase "
              "(forward-backward: each sixteenth's likeliest chord given all its melody), what "
              "the melody alone says of the labels when the future is known; *repetition* plays "
              "the template on the bar that followed the "
              "latest earlier bar like the one just played. The harmony model learns its change "
              "rate per step and its chord bigram from the training songs' labels; the majority "
              "class is the training songs' most frequent labelled chord ("
           << music::name(statistics.majority)
           << "); α (chord-tone share of the training "
              "melody) is "
           << fixed(statistics.model.chord_tone_share, 3) << ".\n\n"
           << "The chooser's tuning was chosen on the validation part (`--part validation`, "
              "sweeping `--change-cost`, `--model-weight`, `--recall-weight`, `--hold-weight`, "
              "`--evidence-weight`, `--song-prior`, `--song-from`, `--song-horizon`, "
              "`--credible-share`, `--forecast-steps`, `--consonance-weight` and "
              "`--recall-chord-weight`, and "
              "the bundled tunes beside it), never on the test part: evidence weight "
           << fixed(tuning.evidence_weight, 2) << ", hold weight " << fixed(tuning.hold_weight, 2)
           << ", model weight β " << fixed(tuning.model_weight, 2) << ", recall weight "
           << fixed(tuning.recall_weight, 2) << ", change cost " << fixed(tuning.change_cost, 3)
           << ", song prior " << fixed(tuning.song_prior, 0) << " sixteenths, from "
           << fixed(tuning.song_from, 0) << " to " << fixed(tuning.song_horizon, 0)
           << " steps ahead, credible share " << fixed(tuning.credible_share, 2)
           << " (a change goes only to a chord at least that share as likely as the likeliest), "
              "consonance weight "
           << fixed(tuning.consonance_weight, 2) << " (for a choice under " << tuning.forecast_steps
           << " steps ahead), recall chord weight " << fixed(tuning.recall_chord_weight, 1)
           << " (the chord struck with a recalled bar before). Strokes and corrections over all "
              "songs:\n\n"
           << "| engine row | strokes | corrective strokes |\n|---|---:|---:|\n";
    for (std::size_t r = 0; r < engines.size(); ++r)
        report << "| " << rows[r].name << " | " << rows[r].strokes << " | " << rows[r].corrections
               << " |\n";
    report << "\n## Reproduction\n\n```\n./run build\nbuild/release/bin/duet-cli judge --pop909 "
              "\"$DUET_POP909_DIR\"";
    if (args.has("--songs"))
        report << " --songs " << *args.value("--songs");
    if (part != "test")
        report << " --part " << part;
    if (args.has("--limit"))
        report << " --limit " << *args.value("--limit");
    if (args.has("--robot-lead"))
        report << " --robot-lead " << *args.value("--robot-lead");
    report << " -o " << *output;
    for (const std::string& file : args.positional())
        report << " " << file;
    if (const auto into = args.value("--summary-into"))
        report << " --summary-into " << *into;
    report << "\n```\n";

    const std::filesystem::path report_path(*output);
    if (report_path.has_parent_path())
        std::filesystem::create_directories(report_path.parent_path());
    std::ofstream out(report_path);
    out << report.str();
    if (!out)
        throw std::runtime_error("cannot write " + report_path.string());
    if (const auto into = args.value("--summary-into"))
        write_report(*into, with_judge_block(read_report(*into), block.str()));
    if (const auto json_path = args.value("--json")) {
        json j = {{"songs", scored.size()},
                  {"phrases", phrase_count},
                  {"bars", bar_count},
                  {"robot_lead", robot_lead},
                  {"statistics",
                   {{"majority", std::string(music::name(statistics.majority))},
                    {"chord_tone_share", statistics.model.chord_tone_share},
                    {"change_at", statistics.model.change_at},
                    {"after", statistics.model.after}}},
                  {"rows", json::array()}};
        const auto rows_json = [](const std::vector<Row>& rs) {
            json out = json::array();
            for (const Row& row : rs)
                out.push_back({{"name", row.name},
                               {"kind", row.kind},
                               {"fit", fit_json(judge::mean_fit(row.songs))},
                               {"downbeat_gap_ms", 1000.0 * mean_abs(row.gaps)},
                               {"strokes", row.strokes},
                               {"corrections", row.corrections}});
            return out;
        };
        j["rows"] = rows_json(rows);
        if (!tunes.empty())
            j["outside"] = {
                {"tunes", tunes.size()}, {"bars", outside.bars}, {"rows", rows_json(outside.rows)}};
        std::ofstream js(*json_path);
        js << j.dump(2) << '\n';
    }
    std::fputs(summary.c_str(), stdout);
    std::fputs(outside_table.c_str(), stdout);
    return 0;
}

const Registration registration{
    {"judge", "score the chords that sound under held-out POP909 melodies, beside references",
     judge_accompaniment}};

} // namespace

} // namespace duet::cli
