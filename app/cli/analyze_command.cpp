// duet-cli analyze: timing metrics of a recorded take (human vs partner), as JSON, a summary and
// (built with the GUI) PNG plots.
#include "args.hpp"
#include "command.hpp"
#include "metrics/analysis.hpp"
#include "metrics/voices.hpp"
#include "midi/midi_file.hpp"
#include "plot_files.hpp"

#ifdef DUET_HAVE_PLOTS
#include "plots/deviation_box_plot.hpp"
#include "plots/piano_roll_plot.hpp"
#include "plots/sae_plot.hpp"
#include "plots/time_gap_plot.hpp"

#endif

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

namespace duet::cli {

namespace {

using json = nlohmann::ordered_json;
namespace m = duet::metrics;

constexpr const char* kUsage = R"(usage: duet-cli analyze TAKE.mid -o DIR [options]

Measures how well the two voices of a take keep together: per-bar time gaps, progression gaps,
phase locking (SI), keystroke MAE/SAE, entropy of the deviations and transfer entropy. Writes
DIR/analysis.json, prints a summary and, when duet-cli is built with Qt 6 Charts, draws four PNG
plots without needing a display: DIR/piano_roll.png (both voices, colour = velocity),
DIR/time_gaps.png (TG per bar), DIR/deviations.png (box plot of the keystroke deviations) and
DIR/sae.png (SAE accumulating over the take).

voices (default: the human is the track named like "melody" or "human", the partner the track
named like "chord", "accompaniment", "robot" or "partner"):
  --human-track NAME      the human's track (name contains NAME, any case)
  --partner-track NAME    the partner's track
  --human-channel N       the human is MIDI channel N (1..16); the partner is --partner-channel
  --partner-channel N     or, without it, every other channel
  --split-key K           one piano: notes at or above MIDI key K are the human, below the partner

bar grid (default: the human's first keystroke is beat 1 of bar 1, at the file's first tempo and
time signature, and the bar lines follow the human's downbeats as a listening musician would: each
lies a bar after the human's heavy beat of the bar before, the bar being the median of the human's
last three bars):
  --bpm BPM               tempo, quarter notes per minute (1..1000)
  --beats-per-bar N       beats per bar (1..64)
  --steady                bars at the steady tempo from the first keystroke on (a metronome's grid)
  --bar-lines FILE        explicit bar-line times in seconds (whitespace or comma separated)

measures:
  --tolerance S           heavy beat: first keystroke within +-S of the bar line (default 0.25)
  --chord-spread S        onsets within S after a keystroke's first join it (default 0.03)
  --match-window S        keystroke matching window (default 0.25)
  --bin-width S           entropy bin width (default 0.01)
  --phase-step S          SI sampling step (default 0.01)
  --te-bins N             transfer entropy: equal-width bins per series (default 4)
  --te-history K          transfer entropy: target history length k (default 1)
  --te-source-history L   transfer entropy: source history length l (default 1)
  --surrogates N          shuffled-source surrogates for the chance level (default 100)
  --seed N                first surrogate seed (default 1)

plots:
  --plot-width PX         width of each PNG (200..8000, default 900)
  --plot-height PX        height of each PNG (150..8000, default 500)
  --no-plots              write no PNG
)";

// ---- JSON ----------------------------------------------------------------------------------

/// A metric as a number or null; an absent one records its reason in `reasons` under `name`.
void put(json& object, json& reasons, const char* name, const m::Metric& metric) {
    if (metric) {
        object[name] = metric.value();
        return;
    }
    object[name] = nullptr;
    reasons[name] = std::string(m::identifier(metric.reason()));
}

json reason_texts() {
    json texts = json::object();
    for (int r = 1; r <= static_cast<int>(m::Reason::not_finite); ++r) {
        const auto reason = static_cast<m::Reason>(r);
        texts[std::string(m::identifier(reason))] = std::string(m::describe(reason));
    }
    return texts;
}

json bar_json(const m::BarResult& bar) {
    json out = {{"number", bar.number}, {"line", bar.line}, {"complete", bar.complete}};
    json reasons = json::object();
    put(out, reasons, "human_beat", bar.human_beat);
    put(out, reasons, "partner_beat", bar.partner_beat);
    put(out, reasons, "time_gap", bar.time_gap);
    put(out, reasons, "human_progression", bar.human_progression);
    put(out, reasons, "partner_progression", bar.partner_progression);
    put(out, reasons, "progression_difference", bar.progression_difference);
    put(out, reasons, "phase_difference", bar.phase_difference);
    put(out, reasons, "phase_locking", bar.phase_locking);
    put(out, reasons, "running_phase_locking", bar.running_phase_locking);
    if (!reasons.empty())
        out["reasons"] = reasons;
    return out;
}

json transfer_entropy_json(const m::TransferEntropyResult& te) {
    json out = {{"transitions", te.transitions}, {"surrogates", te.surrogates}};
    json reasons = json::object();
    put(out, reasons, "bits", te.value);
    put(out, reasons, "surrogate_mean", te.surrogate_mean);
    put(out, reasons, "surrogate_sd", te.surrogate_sd);
    put(out, reasons, "p_value", te.p_value);
    if (!reasons.empty())
        out["reasons"] = reasons;
    return out;
}

json summary_json(const m::Summary& s) {
    json out = {{"bars", s.bars},
                {"bars_measured", s.bars_measured},
                {"human_beats_missing", s.human_beats_missing},
                {"partner_beats_missing", s.partner_beats_missing},
                {"phase_samples", s.phase_samples},
                {"matches", s.matches},
                {"partner_unmatched", s.partner_unmatched},
                {"human_unmatched", s.human_unmatched},
                {"human_keystrokes", s.human_keystrokes},
                {"partner_keystrokes", s.partner_keystrokes},
                {"onsets_rejected", s.onsets_rejected},
                {"bars_past_capacity", s.bars_past_capacity}};
    json reasons = json::object();
    put(out, reasons, "mean_time_gap", s.mean_time_gap);
    put(out, reasons, "time_gap_sd", s.time_gap_sd);
    put(out, reasons, "mean_abs_time_gap", s.mean_abs_time_gap);
    put(out, reasons, "phase_locking", s.phase_locking);
    put(out, reasons, "mae", s.mae);
    put(out, reasons, "sae", s.sae);
    put(out, reasons, "entropy_bits", s.entropy);
    if (!reasons.empty())
        out["reasons"] = reasons;
    return out;
}

json settings_json(const m::TakeAnalysis& a) {
    const m::AnalyzerConfig& c = a.config;
    json grid;
    if (c.grid.anchored_by_human())
        grid = {{"kind", c.grid.follows_human() ? "following" : "tempo"},
                {"bpm", c.grid.bpm()},
                {"beats_per_bar", c.grid.beats_per_bar()},
                {"anchor", "the human's first keystroke is beat 1 of bar 1"}};
    else
        grid = {{"kind", "lines"},
                {"lines", std::vector<double>(c.grid.lines().begin(), c.grid.lines().end())}};
    const m::TransferEntropyOptions& te = a.transfer_entropy_options;
    return {{"grid", grid},
            {"heavy_beat_tolerance", c.heavy_beat_tolerance},
            {"chord_spread", c.chord_spread},
            {"match_window", c.match_window},
            {"entropy_bin_width", c.entropy_bin_width},
            {"phase_sample_step", c.phase_sample_step},
            {"transfer_entropy",
             {{"series", "per-bar progression gaps of each voice"},
              {"target_history", te.target_history},
              {"source_history", te.source_history},
              {"bins", te.bins},
              {"binning", "equal width over each series' range"},
              {"surrogates", te.surrogates},
              {"seed", te.seed}}}};
}

json definitions_json() {
    return {
        {"units", "times in seconds, phases in radians, entropies in bits"},
        {"heavy_beat", "a voice's first keystroke within +-tolerance of the bar line"},
        {"time_gap", "t_human - t_partner at the heavy beats; > 0: the partner struck first"},
        {"progression", "a voice's heavy beat minus its heavy beat in the previous bar"},
        {"progression_difference", "human_progression - partner_progression"},
        {"phase", "2*pi per bar, pinned to the voice's heavy beats, linear between heavy beats of "
                  "consecutive bars, undefined across a missing bar"},
        {"phase_difference", "phi_human - phi_partner at the human's heavy beat, in (-pi, pi]"},
        {"phase_locking", "SI = |mean exp(i(phi_human - phi_partner))| (Eq. 29) over samples every "
                          "phase_sample_step s"},
        {"deviation", "t_human - t_partner of a matched keystroke pair"},
        {"matching", "each partner keystroke, in order, to the nearest free later human "
                     "keystroke within +-match_window"},
        {"mae", "mean |deviation| (Eq. 27)"},
        {"sae", "sum |deviation| (Eq. 28); matches[].running_sae is its running value"},
        {"entropy_bits", "Shannon entropy of the deviations, bins of entropy_bin_width from 0 "
                         "(Eq. 26)"},
        {"transfer_entropy", "Eq. 25 on the per-bar progression gaps; surrogates shuffle the "
                             "source; p_value = (1 + #surrogates >= bits) / (1 + surrogates)"}};
}

json analysis_json(const std::string& source, const m::Voices& voices, const m::TakeAnalysis& a,
                   const json& plots) {
    json bars = json::array();
    for (const auto& bar : a.bars)
        bars.push_back(bar_json(bar));
    json matches = json::array();
    for (const auto& match : a.matches)
        matches.push_back({{"human_index", match.human},
                           {"partner_index", match.partner},
                           {"human_time", match.human_time},
                           {"partner_time", match.partner_time},
                           {"deviation", match.deviation},
                           {"running_sae", match.running_sae}});
    json first_line = a.first_line ? json(a.first_line.value()) : json(nullptr);
    return {
        {"source", source},
        {"voices",
         {{"human", voices.human_source},
          {"partner", voices.partner_source},
          {"human_notes", voices.human.size()},
          {"partner_notes", voices.partner.size()}}},
        {"plots", plots},
        {"settings", settings_json(a)},
        {"definitions", definitions_json()},
        {"reason_texts", reason_texts()},
        {"first_line", first_line},
        {"summary", summary_json(a.summary)},
        {"missing_bars", {{"human", a.missing_human_bars}, {"partner", a.missing_partner_bars}}},
        {"transfer_entropy",
         {{"partner_to_human", transfer_entropy_json(a.partner_to_human)},
          {"human_to_partner", transfer_entropy_json(a.human_to_partner)}}},
        {"bars", bars},
        {"matches", matches},
        {"keystrokes", {{"human", a.human_keystrokes}, {"partner", a.partner_keystrokes}}}};
}

// ---- input ---------------------------------------------------------------------------------

std::vector<double> read_bar_lines(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error(path.string() + ": cannot open the bar-line file");
    std::stringstream text;
    text << in.rdbuf();
    std::string all = text.str();
    for (char& c : all)
        if (c == ',')
            c = ' ';
    std::istringstream words(all);
    std::vector<double> lines;
    std::string word;
    while (words >> word) {
        std::size_t used = 0;
        double value = 0.0;
        try {
            value = std::stod(word, &used);
        } catch (const std::exception&) {
            used = 0;
        }
        if (used != word.size())
            throw std::runtime_error(path.string() + ": '" + word + "' is not a time in seconds");
        lines.push_back(value);
    }
    if (lines.empty())
        throw std::runtime_error(path.string() + ": no bar-line times");
    return lines;
}

m::Voices pick_voices(const Args& args, const midi::Sequence& take, const std::string& source) {
    const bool by_track = args.has("--human-track") || args.has("--partner-track");
    const bool by_channel = args.has("--human-channel") || args.has("--partner-channel");
    const bool by_key = args.has("--split-key");
    if (by_track + by_channel + by_key > 1)
        throw UsageError("choose the voices by track, by channel or by split key, not several");
    if (by_key)
        return m::split_by_key(m::all_notes(take),
                               static_cast<int>(args.number_or("--split-key", 60, 0, 127)));
    if (by_channel) {
        if (!args.has("--human-channel"))
            throw UsageError("--partner-channel needs --human-channel");
        const int human = static_cast<int>(args.number_or("--human-channel", 1, 1, 16)) - 1;
        std::optional<int> partner;
        if (args.has("--partner-channel"))
            partner = static_cast<int>(args.number_or("--partner-channel", 1, 1, 16)) - 1;
        return m::split_by_channel(m::all_notes(take), human, partner);
    }
    return m::split_by_tracks(take, source, args.value_or("--human-track", ""),
                              args.value_or("--partner-track", ""));
}

m::AnalysisOptions pick_options(const Args& args, const midi::Sequence& take) {
    m::AnalysisOptions options;
    m::AnalyzerConfig& c = options.analyzer;
    if (const auto file = args.value("--bar-lines")) {
        if (args.has("--bpm") || args.has("--beats-per-bar") || args.has("--steady"))
            throw UsageError("--bar-lines replaces --bpm, --beats-per-bar and --steady");
        c.grid = m::BarGrid::from_lines(read_bar_lines(*file));
    } else {
        const double bpm = args.number_or("--bpm", take.tempo_map.front().bpm, 1, 1000);
        const int beats =
            static_cast<int>(args.number_or("--beats-per-bar", take.beats_per_bar, 1, 64));
        c.grid = args.has("--steady") ? m::BarGrid::from_tempo(bpm, beats)
                                      : m::BarGrid::following(bpm, beats);
    }
    c.heavy_beat_tolerance = args.number_or("--tolerance", c.heavy_beat_tolerance, 0, 60);
    c.chord_spread = args.number_or("--chord-spread", c.chord_spread, 0, 10);
    c.match_window = args.number_or("--match-window", c.match_window, 0, 60);
    c.entropy_bin_width = args.number_or("--bin-width", c.entropy_bin_width, 1e-6, 10);
    c.phase_sample_step = args.number_or("--phase-step", c.phase_sample_step, 1e-6, 10);
    m::TransferEntropyOptions& te = options.transfer_entropy;
    te.bins = static_cast<int>(args.number_or("--te-bins", te.bins, 2, 64));
    te.target_history = static_cast<int>(args.number_or("--te-history", te.target_history, 1, 8));
    te.source_history =
        static_cast<int>(args.number_or("--te-source-history", te.source_history, 1, 8));
    te.surrogates = static_cast<int>(args.number_or("--surrogates", te.surrogates, 0, 100000));
    te.seed = static_cast<std::uint64_t>(args.number_or("--seed", 1, 0, 9e15));
    return options;
}

// ---- plots ---------------------------------------------------------------------------------

/// The four plots of a take.
PlotFiles take_plots(const Args& args, const std::filesystem::path& dir, const m::Voices& voices,
                     const m::TakeAnalysis& analysis) {
#ifdef DUET_HAVE_PLOTS
    return write_plots(args, dir, [&](QSize size) {
        return NamedImages{
            {"piano_roll", ui::draw_piano_roll(ui::piano_roll_data(voices, analysis.bars), size)},
            {"time_gaps", ui::draw_time_gaps(ui::time_gap_data(analysis), size)},
            {"deviations", ui::draw_deviation_box(ui::deviation_box_data(analysis), size)},
            {"sae", ui::draw_sae(ui::sae_data(analysis), size)}};
    });
#else
    (void)voices;
    (void)analysis;
    return write_plots(args, dir);
#endif
}

// ---- summary -------------------------------------------------------------------------------

std::string shown(const m::Metric& metric, const char* format) {
    if (!metric)
        return "n/a (" + std::string(metric.reason_text()) + ")";
    char text[64];
    std::snprintf(text, sizeof text, format, metric.value());
    return text;
}

std::string bar_list(const std::vector<std::size_t>& bars) {
    std::string out;
    for (std::size_t i = 0; i < bars.size() && i < 12; ++i)
        out += (i ? ", " : bars.size() == 1 ? " (bar " : " (bars ") + std::to_string(bars[i]);
    if (bars.size() > 12)
        out += ", ...";
    return bars.empty() ? out : out + ")";
}

void print_transfer_entropy(const char* direction, const m::TransferEntropyResult& te) {
    std::printf("  TE %s: %s", direction, shown(te.value, "%.4f bits").c_str());
    if (te.value && te.surrogate_mean)
        std::printf(" (chance %.4f +- %.4f over %d shuffles, p = %.3f)", te.surrogate_mean.value(),
                    te.surrogate_sd.value_or(0.0), te.surrogates, te.p_value.value_or(1.0));
    std::printf("\n");
}

void print_summary(const std::string& source, const m::Voices& voices, const m::TakeAnalysis& a,
                   std::size_t tempo_changes) {
    const m::Summary& s = a.summary;
    std::printf("%s: human = %s (%zu notes), partner = %s (%zu notes)\n", source.c_str(),
                voices.human_source.c_str(), voices.human.size(), voices.partner_source.c_str(),
                voices.partner.size());
    for (const auto& [voice, notes] :
         {std::pair{"human", &voices.human}, {"partner", &voices.partner}})
        if (notes->empty())
            std::printf("  note: the %s voice has no notes; check the voice options\n", voice);
    if (tempo_changes > 0 && a.config.grid.is_tempo())
        std::printf("  note: the file changes tempo %zu times; bars follow %.2f BPM (use "
                    "--bar-lines for a changing tempo)\n",
                    tempo_changes, a.config.grid.bpm());
    std::printf("  bars: %zu, measured %zu; human downbeat missing in %zu%s, partner in %zu%s\n",
                s.bars, s.bars_measured, s.human_beats_missing,
                bar_list(a.missing_human_bars).c_str(), s.partner_beats_missing,
                bar_list(a.missing_partner_bars).c_str());
    std::printf("  time gap (human - partner): mean %s, sd %s, mean |TG| %s\n",
                shown(s.mean_time_gap, "%+.4f s").c_str(), shown(s.time_gap_sd, "%.4f s").c_str(),
                shown(s.mean_abs_time_gap, "%.4f s").c_str());
    std::printf("  SI: %s over %zu samples\n", shown(s.phase_locking, "%.5f").c_str(),
                s.phase_samples);
    std::printf("  keystrokes: %zu matched, %zu partner unmatched, %zu human unmatched\n",
                s.matches, s.partner_unmatched, s.human_unmatched);
    std::printf("  MAE %s, SAE %s, entropy %s (bins of %g s)\n", shown(s.mae, "%.4f s").c_str(),
                shown(s.sae, "%.4f s").c_str(), shown(s.entropy, "%.3f bits").c_str(),
                a.config.entropy_bin_width);
    print_transfer_entropy("partner -> human", a.partner_to_human);
    print_transfer_entropy("human -> partner", a.human_to_partner);
    if (s.onsets_rejected > 0)
        std::printf("  note: %zu onsets were not usable times and were skipped\n",
                    s.onsets_rejected);
    if (s.bars_past_capacity > 0)
        std::printf("  note: %zu bars lie too far out to be measured\n", s.bars_past_capacity);
}

int analyze(std::span<char* const> argv) {
    const Args args(argv,
                    {"-o",
                     "--output",
                     "--human-track",
                     "--partner-track",
                     "--human-channel",
                     "--partner-channel",
                     "--split-key",
                     "--bpm",
                     "--beats-per-bar",
                     "--bar-lines",
                     "--tolerance",
                     "--chord-spread",
                     "--match-window",
                     "--bin-width",
                     "--phase-step",
                     "--te-bins",
                     "--te-history",
                     "--te-source-history",
                     "--surrogates",
                     "--seed",
                     "--plot-width",
                     "--plot-height"},
                    {"--help", "-h", "--no-plots", "--steady"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    if (args.positional().size() != 1)
        throw UsageError("analyze takes one MIDI file\n\n" + std::string(kUsage));
    const auto output = args.value("-o") ? args.value("-o") : args.value("--output");
    if (!output)
        throw UsageError("analyze needs -o DIR\n\n" + std::string(kUsage));

    const std::string source = args.positional().front();
    const midi::Sequence take = midi::read_file(source);
    const m::Voices voices = pick_voices(args, take, source);
    const m::AnalysisOptions options = pick_options(args, take);
    const m::TakeAnalysis analysis = m::analyze_take(voices.human, voices.partner, options);

    const std::filesystem::path dir(*output);
    std::filesystem::create_directories(dir);
    const PlotFiles plots = take_plots(args, dir, voices, analysis);
    const auto path = dir / "analysis.json";
    std::ofstream out(path);
    out << analysis_json(source, voices, analysis, plots_json(plots)).dump(2) << '\n';
    out.close();
    if (!out)
        throw std::runtime_error(path.string() + ": could not write the analysis");

    print_summary(source, voices, analysis, take.tempo_map.size() - 1);
    std::printf("wrote %s\n", path.string().c_str());
    print_plots(plots);
    return 0;
}

const Registration registration{
    {"analyze", "timing metrics of a take (time gaps, SI, MAE/SAE, entropy, TE) as JSON", analyze}};

} // namespace

} // namespace duet::cli
