// duet-cli anticipation: what deciding the next bar's chord `lead` before the bar line costs in
// chord accuracy, measured on POP909's next-bar task for an LSTM and the template baseline.
#include "args.hpp"
#include "command.hpp"
#include "data/pop909.hpp"
#include "data/split.hpp"
#include "data/time_warp.hpp"
#include "model/anticipation.hpp"
#include "model/chord_model.hpp"
#include "model/evaluation.hpp"
#include "model/lstm_chord_model.hpp"
#include "model/template_chord_model.hpp"
#include "paths/paths.hpp"
#include "pop909_args.hpp"

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <sys/utsname.h>

namespace duet::cli {

namespace {

constexpr const char* kUsage =
    R"(usage: duet-cli anticipation --pop909 DIR [options]

Measures what anticipation costs. On the next-bar task (Eq. 12: the melody of bar p-1 and the
chord of bar p-1 -> the chord of bar p) of the song split (8:1:1), it scores an LSTM and the
template baseline as if the chord were decided `lead` before the end of bar p-1: at the data's
90 BPM a sixteenth step lasts 1/6 s, so the last ceil(lead / step) steps are unheard, and each is
replaced by the last heard token (the sounding note held; see model::anticipated_bar). Leads
0, 50, ..., 500 ms. Prints strict and top-2 accuracy per lead, the predictions lost and gained
against lead 0, the least-squares cost per 50 ms of lead and the drops at 50, 100 and 150 ms.

options:
  --pop909 DIR          the data set (required)
  --model FILE          the LSTM (default: the shipped resources/models/chord-lstm.duetlstm)
  --songs N             load only songs 1..N; the split is then over those songs, so the
                        LSTM's training songs may be among the scored ones (default: all)
  --seed N              split seed (default 909, the seed the shipped model was trained with)
  --validation          also score the validation part
  --max-lead MS         the last lead of the sweep (default 500)
  --lead-step MS        the sweep's step (default 50)
  -o, --output FILE     write the figures as Markdown (docs/anticipation.md)
  --json FILE           write the figures as JSON
)";

/// One predictor's figures at one lead.
struct LeadScore {
    double strict = 0.0;
    double top2 = 0.0;
    std::size_t lost = 0;   ///< right at lead 0, wrong here
    std::size_t gained = 0; ///< wrong at lead 0, right here
    double drop = 0.0;      ///< strict accuracy at lead 0 minus here, percentage points
    double margin = 0.0;    ///< half-width of the drop's 95 % interval, percentage points
};

struct PredictorSweep {
    std::string name;
    std::vector<LeadScore> leads; ///< indexed like Sweep::lead_ms
};

struct PartSweep {
    std::string part; ///< "test" or "validation"
    std::size_t examples = 0;
    std::size_t songs = 0;
    std::vector<PredictorSweep> predictors;
};

struct Sweep {
    std::uint64_t seed = data::kDefaultSplitSeed;
    std::size_t songs = 0; ///< songs loaded
    std::vector<int> lead_ms;
    std::vector<int> unheard; ///< steps unheard per lead
    std::vector<PartSweep> parts;
};

/// The predictions of one model over one part with `unheard` steps unheard: the scores and
/// whether each example was right.
struct Scored {
    model::ChordScores scores;
    std::vector<bool> right;
};

Scored score(model::ChordModel& model, std::span<const data::Example> examples,
             std::span<const std::size_t> part, int unheard) {
    Scored out;
    out.right.reserve(part.size());
    for (const std::size_t i : part) {
        const data::Example& e = examples[i];
        const music::BarTokens bar = model::anticipated_bar(e.melody, unheard);
        const model::ChordProbabilities p = model.predict(bar, e.previous_chord);
        // Judged against the melody as played (as eval does), not the anticipated one.
        out.scores.add(e.target, p, e.melody);
        out.right.push_back(model::most_likely(p) == e.target);
    }
    return out;
}

/// The half-width of the normal 95 % interval of a paired difference of accuracies on n examples
/// (the same examples scored twice), of which `lost` went from right to wrong and `gained` the
/// other way: 1.96 sqrt(lost + gained - (lost - gained)^2 / n) / n.
double paired_margin(std::size_t lost, std::size_t gained, std::size_t n) {
    if (n == 0)
        return 0.0;
    const auto b = static_cast<double>(lost);
    const auto c = static_cast<double>(gained);
    const auto count = static_cast<double>(n);
    return 1.96 * std::sqrt(std::max(0.0, b + c - (b - c) * (b - c) / count)) / count;
}

PredictorSweep sweep_predictor(const std::string& name, model::ChordModel& model,
                               std::span<const data::Example> examples,
                               std::span<const std::size_t> part, const std::vector<int>& unheard) {
    // Leads with the same number of unheard steps see the same bars: score each count once.
    std::set<int> counts(unheard.begin(), unheard.end());
    counts.insert(0);
    std::map<int, Scored> by_steps;
    for (const int n : counts)
        by_steps.emplace(n, score(model, examples, part, n));
    const Scored& base = by_steps.at(0);
    PredictorSweep sweep{name, {}};
    for (const int n : unheard) {
        const Scored& s = by_steps.at(n);
        LeadScore row;
        row.strict = model::strict_accuracy(s.scores.confusion);
        row.top2 = s.scores.top2_accuracy();
        for (std::size_t i = 0; i < s.right.size(); ++i) {
            row.lost += base.right[i] && !s.right[i] ? 1 : 0;
            row.gained += !base.right[i] && s.right[i] ? 1 : 0;
        }
        row.drop = 100.0 * (model::strict_accuracy(base.scores.confusion) - row.strict);
        row.margin = 100.0 * paired_margin(row.lost, row.gained, s.right.size());
        sweep.leads.push_back(row);
    }
    return sweep;
}

/// Least-squares slope of strict accuracy (percentage points) against lead, per 50 ms.
double cost_per_50ms(const std::vector<int>& lead_ms, const PredictorSweep& p) {
    const auto n = static_cast<double>(lead_ms.size());
    if (lead_ms.size() < 2)
        return 0.0;
    double mean_x = 0.0;
    double mean_y = 0.0;
    for (std::size_t i = 0; i < lead_ms.size(); ++i) {
        mean_x += lead_ms[i] / n;
        mean_y += 100.0 * p.leads[i].strict / n;
    }
    double sxy = 0.0;
    double sxx = 0.0;
    for (std::size_t i = 0; i < lead_ms.size(); ++i) {
        const double dx = lead_ms[i] - mean_x;
        sxy += dx * (100.0 * p.leads[i].strict - mean_y);
        sxx += dx * dx;
    }
    // A cost is a loss of accuracy: positive when accuracy falls with the lead.
    return sxx == 0.0 ? 0.0 : -50.0 * sxy / sxx;
}

/// The figures at lead `ms`, or null when `ms` is not in the sweep.
const LeadScore* at_lead(const std::vector<int>& lead_ms, const PredictorSweep& p, int ms) {
    for (std::size_t i = 0; i < lead_ms.size(); ++i)
        if (lead_ms[i] == ms)
            return &p.leads[i];
    return nullptr;
}

std::string format(const char* pattern, double value) {
    char text[32];
    std::snprintf(text, sizeof text, pattern, value);
    return text;
}

/// "0.41 ± 0.82": a drop and its 95 % half-width, percentage points.
std::string drop_text(const LeadScore& s) {
    return format("%.2f", s.drop) + " ± " + format("%.2f", s.margin);
}

constexpr std::array<int, 3> kDropLeads = {50, 100, 150};

void print_sweep(const Sweep& sweep) {
    for (const PartSweep& part : sweep.parts) {
        std::printf("\n%s part: %zu examples from %zu songs\n", part.part.c_str(), part.examples,
                    part.songs);
        std::printf("%16s", "");
        for (const PredictorSweep& p : part.predictors)
            std::printf(" | %-50.50s", p.name.c_str());
        std::printf("\nlead ms  unheard");
        for (std::size_t i = 0; i < part.predictors.size(); ++i)
            std::printf(" | strict %%  top-2 %%  drop pp  ± 95 %%   lost  gained");
        std::printf("\n");
        for (std::size_t i = 0; i < sweep.lead_ms.size(); ++i) {
            std::printf("%7d  %7d", sweep.lead_ms[i], sweep.unheard[i]);
            for (const PredictorSweep& p : part.predictors) {
                const LeadScore& s = p.leads[i];
                std::printf(" | %8.2f %8.2f %8.2f %7.2f %6zu %7zu", 100.0 * s.strict,
                            100.0 * s.top2, s.drop, s.margin, s.lost, s.gained);
            }
            std::printf("\n");
        }
        for (const PredictorSweep& p : part.predictors) {
            std::printf("%s, %s: cost %.2f pp of strict accuracy per 50 ms (least squares)",
                        p.name.c_str(), part.part.c_str(), cost_per_50ms(sweep.lead_ms, p));
            for (const int ms : kDropLeads)
                if (const LeadScore* s = at_lead(sweep.lead_ms, p, ms))
                    std::printf("; drop at %d ms %s pp", ms, drop_text(*s).c_str());
            std::printf("\n");
        }
    }
}

std::string machine() {
    std::string cpu = "unknown CPU";
    std::ifstream info("/proc/cpuinfo");
    for (std::string line; std::getline(info, line);)
        if (line.rfind("model name", 0) == 0 && line.find(':') != std::string::npos) {
            cpu = line.substr(line.find(':') + 2);
            break;
        }
    utsname name{};
    std::string system = "unknown system";
    if (uname(&name) == 0)
        system = std::string(name.sysname) + " " + name.release + " " + name.machine;
    return cpu + ", " + std::to_string(std::thread::hardware_concurrency()) + " cores, " + system;
}

void write_markdown(std::ostream& out, const Sweep& sweep, const std::string& command,
                    double seconds) {
    out << "# Anticipation: what deciding early costs\n\n"
        << "Generated by `duet-cli anticipation` (see Reproduction); every figure below comes "
           "from that one command.\n\n"
        << "The accompaniment engine (`accompany::Engine`) can decide the next bar's chord at "
           "the bar line (the paper) or `lead` seconds before it, so that the cue can go out "
           "`lead` early (DecisionMode::anticipate). A decision before the bar line has not heard "
           "the bar's last steps. This measures the price on the data: the next-bar task of "
           "Eq. 12 (the melody of bar p−1 and the chord of bar p−1 → the chord of bar p; the "
           "previous chord is the annotated one, as in `duet-cli eval`), on the song split "
           "(8:1:1, seed "
        << sweep.seed << ", over the " << sweep.songs
        << " songs loaded), for the LSTM and the template baseline.\n\n"
        << "**Lead to steps.** POP909's songs are stretched to " << data::kTargetBpm
        << " BPM, so a sixteenth step lasts 60 / 90 / 4 = 1/6 s (166.7 ms). With lead L the "
           "last ceil(L / step) steps are unheard (`model::unheard_steps`; a step ending exactly "
           "at the decision is heard, as in the engine): 50–150 ms leave 1 step unheard, "
           "200–300 ms 2, 350–500 ms 3. The cost is therefore a staircase, not a line; the "
           "least-squares slope below summarises it per 50 ms.\n\n"
        << "**The approximation.** The engine extrapolates the unheard steps from the notes: the "
           "note sounding at the decision runs on to the bar line, a released one leaves rests, "
           "and a note begun in the step under way is already seen. Token data has no note-off "
           "times, so here each unheard step is the last heard token (`model::anticipated_bar`): "
           "a heard rest stays a rest, and a heard note is taken to be still held, even where "
           "the pianist released it within that step. The step under way at the decision counts "
           "as wholly unheard. Scores (top-2 included) are otherwise computed as "
           "`duet-cli eval` computes them, so lead 0 reproduces eval's next-bar, split-by-song "
           "row of the same model.\n\n"
        << "Lost / gained: examples right at lead 0 and wrong at that lead, and the reverse; "
           "their difference over the examples is the drop. ± gives the half-width of the "
           "drop's 95 % interval for these examples (normal approximation of the paired "
           "difference: 1.96 √(lost + gained − (lost − gained)² / n) / n); a drop inside it is "
           "not told apart from none.\n\n";
    for (const PartSweep& part : sweep.parts) {
        out << "## " << (part.part == "test" ? "Test" : "Validation") << " part (" << part.examples
            << " examples, " << part.songs << " songs)\n\n| lead ms | unheard steps |";
        for (const PredictorSweep& p : part.predictors)
            out << ' ' << p.name << " strict % | top-2 % | drop pp (± 95 %) | lost / gained |";
        out << "\n|---:|---:|";
        for (std::size_t i = 0; i < part.predictors.size(); ++i)
            out << "---:|---:|---:|---:|";
        out << '\n';
        for (std::size_t i = 0; i < sweep.lead_ms.size(); ++i) {
            out << "| " << sweep.lead_ms[i] << " | " << sweep.unheard[i] << " |";
            for (const PredictorSweep& p : part.predictors) {
                const LeadScore& s = p.leads[i];
                out << ' ' << format("%.2f", 100.0 * s.strict) << " | "
                    << format("%.2f", 100.0 * s.top2) << " | " << drop_text(s) << " | " << s.lost
                    << " / " << s.gained << " |";
            }
            out << '\n';
        }
        out << "\n| predictor | cost per 50 ms, pp (least squares over " << sweep.lead_ms.front()
            << "–" << sweep.lead_ms.back() << " ms) |";
        for (const int ms : kDropLeads)
            out << " drop at " << ms << " ms, pp |";
        out << " drop at " << sweep.lead_ms.back() << " ms, pp |";
        out << "\n|---|---:|";
        for (std::size_t i = 0; i <= kDropLeads.size(); ++i)
            out << "---:|";
        out << '\n';
        for (const PredictorSweep& p : part.predictors) {
            out << "| " << p.name << " | " << format("%.2f", cost_per_50ms(sweep.lead_ms, p))
                << " |";
            for (const int ms : kDropLeads) {
                const LeadScore* s = at_lead(sweep.lead_ms, p, ms);
                out << ' ' << (s != nullptr ? drop_text(*s) : std::string("–")) << " |";
            }
            out << ' ' << drop_text(p.leads.back()) << " |";
            out << '\n';
        }
        out << '\n';
        for (const PredictorSweep& p : part.predictors) {
            const LeadScore& last = p.leads.back();
            const bool told_apart = std::abs(last.drop) > last.margin;
            out << "- " << p.name << ": at " << sweep.lead_ms.back() << " ms ("
                << sweep.unheard.back() << " steps unheard) strict accuracy "
                << (last.drop >= 0.0 ? "falls" : "rises") << " by "
                << format("%.2f", std::abs(last.drop)) << " pp, "
                << (told_apart ? "more than" : "within") << " its 95 % interval (± "
                << format("%.2f", last.margin) << " pp); " << last.lost << " examples lost, "
                << last.gained << " gained.\n";
        }
        if (part.part == "validation")
            out << "\nThe validation part is not held out in the way the test part is: when the "
                   "LSTM's training chose its epoch by the validation loss (the shipped model's "
                   "did), that choice favours its accuracy on whole bars here, so this part may "
                   "overstate what anticipation costs. Read the test part first.\n";
        out << '\n';
    }
    out << "## Machine\n\n"
        << machine() << "; the whole run (loading POP909 included) took " << format("%.1f", seconds)
        << " s wall. Only that time depends on the machine: loading, the split and both "
           "models are deterministic (the LSTM's float sums could differ in the last bits on "
           "another CPU or compiler, which moves a figure only if it flips a near tie).\n\n"
        << "## Reproduction\n\n```\n./run build\n"
        << command << "\n```\n";
}

nlohmann::ordered_json sweep_json(const Sweep& sweep) {
    nlohmann::ordered_json out;
    out["bpm"] = data::kTargetBpm;
    out["seed"] = sweep.seed;
    out["songs"] = sweep.songs;
    out["lead_ms"] = sweep.lead_ms;
    out["unheard_steps"] = sweep.unheard;
    out["parts"] = nlohmann::ordered_json::array();
    for (const PartSweep& part : sweep.parts) {
        nlohmann::ordered_json p;
        p["part"] = part.part;
        p["examples"] = part.examples;
        p["songs"] = part.songs;
        p["predictors"] = nlohmann::ordered_json::array();
        for (const PredictorSweep& predictor : part.predictors) {
            nlohmann::ordered_json q;
            q["name"] = predictor.name;
            q["cost_per_50ms_pp"] = cost_per_50ms(sweep.lead_ms, predictor);
            q["strict"] = nlohmann::ordered_json::array();
            q["top2"] = nlohmann::ordered_json::array();
            q["lost"] = nlohmann::ordered_json::array();
            q["gained"] = nlohmann::ordered_json::array();
            q["drop_pp"] = nlohmann::ordered_json::array();
            q["drop_margin_pp"] = nlohmann::ordered_json::array();
            for (const LeadScore& s : predictor.leads) {
                q["strict"].push_back(s.strict);
                q["top2"].push_back(s.top2);
                q["lost"].push_back(s.lost);
                q["gained"].push_back(s.gained);
                q["drop_pp"].push_back(s.drop);
                q["drop_margin_pp"].push_back(s.margin);
            }
            p["predictors"].push_back(q);
        }
        out["parts"].push_back(p);
    }
    return out;
}

std::filesystem::path shipped_model() {
    return paths::resource_path("models/chord-lstm.duetlstm");
}

/// The command line as the report shows it: the data set's folder as "$DUET_POP909_DIR" when it
/// is that variable's value, the rest as given.
std::string reproduction(std::span<char* const> argv) {
    const char* env = std::getenv("DUET_POP909_DIR");
    std::string line = "duet-cli anticipation";
    for (std::size_t i = 0; i < argv.size(); ++i) {
        const std::string arg = argv[i];
        const bool data_dir = i > 0 && std::string_view(argv[i - 1]) == "--pop909";
        line += ' ';
        line += data_dir && env != nullptr && arg == env ? "\"$DUET_POP909_DIR\"" : arg;
    }
    return line;
}

std::size_t song_count(std::span<const data::Example> examples, std::span<const std::size_t> part) {
    std::set<int> songs;
    for (const std::size_t i : part)
        songs.insert(examples[i].song_id);
    return songs.size();
}

int anticipation(std::span<char* const> argv) {
    const auto started = std::chrono::steady_clock::now();
    const Args args(argv,
                    {"--pop909", "--model", "--songs", "--seed", "--max-lead", "--lead-step", "-o",
                     "--output", "--json"},
                    {"--validation", "--help", "-h"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    const auto root = args.value("--pop909");
    if (!root || !args.positional().empty())
        throw UsageError(std::string("anticipation needs --pop909 DIR and no other arguments\n\n") +
                         kUsage);
    const auto output = args.value("-o") ? args.value("-o") : args.value("--output");
    const auto seed = static_cast<std::uint64_t>(
        args.number_or("--seed", static_cast<double>(data::kDefaultSplitSeed), 0, 1e15));
    const int max_lead = static_cast<int>(args.number_or("--max-lead", 500, 0, 2000));
    const int lead_step = static_cast<int>(args.number_or("--lead-step", 50, 1, 2000));

    const data::Pop909Options load_options = pop909_options(args);
    const std::filesystem::path model_file =
        args.value("--model") ? std::filesystem::path(*args.value("--model")) : shipped_model();
    model::LstmChordModel lstm = model::LstmChordModel::load(model_file);
    model::TemplateChordModel template_model;

    const data::Pop909 set = data::load_pop909(*root, load_options);
    const data::ExampleSets sets = data::build_example_sets(set.songs);
    const std::vector<data::Example>& examples = sets.next_bar;
    const data::Split split = data::split_by_song(examples, seed);
    std::printf("songs: %zu loaded, %zu skipped; next-bar examples %zu; split by song, seed %llu\n",
                set.songs.size(), set.skipped.size(), examples.size(),
                static_cast<unsigned long long>(seed));

    Sweep sweep;
    sweep.seed = seed;
    sweep.songs = set.songs.size();
    for (int ms = 0; ms <= max_lead; ms += lead_step) {
        sweep.lead_ms.push_back(ms);
        sweep.unheard.push_back(model::unheard_steps(ms / 1000.0, data::kTargetBpm));
    }
    std::vector<std::pair<std::string, const std::vector<std::size_t>*>> parts = {
        {"test", &split.test}};
    if (args.has("--validation"))
        parts.emplace_back("validation", &split.validation);
    for (const auto& [name, indices] : parts) {
        PartSweep part{name, indices->size(), song_count(examples, *indices), {}};
        part.predictors.push_back(
            sweep_predictor(model_file.stem().string(), lstm, examples, *indices, sweep.unheard));
        part.predictors.push_back(
            sweep_predictor("template", template_model, examples, *indices, sweep.unheard));
        sweep.parts.push_back(std::move(part));
    }
    print_sweep(sweep);

    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    if (output) {
        std::ofstream out(*output);
        if (!out)
            throw std::runtime_error("anticipation: cannot write " + *output);
        write_markdown(out, sweep, reproduction(argv), seconds);
        std::printf("wrote %s\n", output->c_str());
    }
    if (const auto json_file = args.value("--json")) {
        std::ofstream out(*json_file);
        if (!out)
            throw std::runtime_error("anticipation: cannot write " + *json_file);
        out << sweep_json(sweep).dump(2) << '\n';
        std::printf("wrote %s\n", json_file->c_str());
    }
    return 0;
}

const Registration registration{
    {"anticipation",
     "measure what deciding the next bar's chord `lead` early costs in accuracy (POP909)",
     anticipation}};

} // namespace

} // namespace duet::cli
