// duet-cli eval: score the chord baselines and LSTM models on POP909's test parts and write the
// model report (Markdown tables and, with the GUI built, confusion-matrix PNGs).
#include "args.hpp"
#include "command.hpp"
#include "data/pop909.hpp"
#include "data/split.hpp"
#include "model/chord_model.hpp"
#include "model/evaluation.hpp"
#include "model/lstm_chord_model.hpp"
#include "model/template_chord_model.hpp"
#include "music/chord.hpp"
#include "plot_files.hpp"
#include "report_block.hpp"

#ifdef DUET_HAVE_PLOTS
#include "plots/confusion_matrix_plot.hpp"
#endif

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace duet::cli {

namespace {

constexpr const char* kUsage =
    R"(usage: duet-cli eval --pop909 DIR [--model FILE]... [--train-log FILE]... -o REPORT.md

Scores the majority-class baseline, the template baseline and each LSTM model on the test part of
every task (Algorithm-1 pairs, same-bar, next-bar) under both splits (by example, by song; seed
909) and writes a Markdown report: strict, refined and top-2 accuracy, note-in-chord ratio, the
entropy (bits) and coverage of the predicted chords, per-class recall and confusion matrices.
The refined accuracy's confidence table comes from the training pairs of the same split. With the
GUI built, it also draws confusion-*.png next to the report.

  --pop909 DIR          the data set (required)
  --model FILE          an LSTM model file (repeatable)
  --train-log FILE      a training log (the `duet-train` command line, then its output),
                        quoted in the report: its first 3 and last 3 lines (repeatable)
  -o, --output FILE     the report to write (required)
)";

const std::array<const char*, 3> kTasks = {"pairs", "same-bar", "next-bar"};
const std::array<const char*, 2> kSplits = {"example", "song"};

/// A predictor: a name and the probabilities it gives an example.
struct Predictor {
    std::string name;
    std::function<model::ChordProbabilities(const data::Example&)> predict;
};

const std::vector<data::Example>& task_examples(const data::ExampleSets& sets, int task) {
    return task == 0 ? sets.chord_pairs : task == 1 ? sets.same_bar : sets.next_bar;
}

data::Split split_of(std::span<const data::Example> examples, int split) {
    return split == 0 ? data::split_by_example(examples.size()) : data::split_by_song(examples);
}

/// The substitute groups of Algorithm 2 from the training pairs: for every (song, bar) the set of
/// chord classes Algorithm 1 found in that bar; pairs outside the annotated bars are left out.
model::ConfidenceTable training_confidence(std::span<const data::Example> pairs,
                                           std::span<const std::size_t> training) {
    std::map<std::pair<int, int>, unsigned> groups;
    for (const std::size_t i : training) {
        if (pairs[i].bar < 0)
            continue;
        groups[{pairs[i].song_id, pairs[i].bar}] |= 1U << music::index(pairs[i].target);
    }
    std::vector<unsigned> sets;
    sets.reserve(groups.size());
    for (const auto& [key, set] : groups)
        sets.push_back(set);
    return model::confidence_from_groups(sets);
}

model::ChordProbabilities majority_of(std::span<const data::Example> examples,
                                      std::span<const std::size_t> training) {
    std::array<double, music::kChordCount> counts{};
    for (const std::size_t i : training)
        counts[static_cast<std::size_t>(music::index(examples[i].target))] += 1.0;
    model::ChordProbabilities p{};
    for (std::size_t c = 0; c < counts.size(); ++c)
        p[c] = static_cast<float>(counts[c] /
                                  static_cast<double>(std::max<std::size_t>(1, training.size())));
    return p;
}

std::string percent(double share) {
    char text[16];
    std::snprintf(text, sizeof text, "%.2f", 100.0 * share);
    return text;
}

std::string fixed(double value, int digits) {
    char text[32];
    std::snprintf(text, sizeof text, "%.*f", digits, value);
    return text;
}

struct Row {
    std::string predictor;
    model::ChordScores scores;
    double refined = 0.0;
};

/// The score columns of a summary row, from " | strict" to the coverage's closing bar.
std::string score_cells(const Row& row) {
    const model::ConfusionMatrix& c = row.scores.confusion;
    return " | " + percent(model::strict_accuracy(c)) + " | " + percent(model::mean_recall(c)) +
           " | " + percent(row.refined) + " | " + percent(row.scores.top2_accuracy()) + " | " +
           percent(row.scores.note_in_chord_ratio()) + " | " +
           fixed(model::prediction_entropy_bits(c), 2) + " | " +
           std::to_string(model::coverage(c)) + "/7 |";
}

void write_matrix(std::ostream& out, const model::ConfusionMatrix& confusion) {
    out << "| true \\ predicted |";
    for (const music::Chord c : music::kAllChords)
        out << ' ' << music::name(c) << " |";
    out << "\n|---|";
    for (std::size_t c = 0; c < music::kAllChords.size(); ++c)
        out << "---:|";
    out << '\n';
    for (std::size_t i = 0; i < music::kAllChords.size(); ++i) {
        out << "| " << music::name(music::kAllChords[i]) << " |";
        for (const std::size_t count : confusion[i])
            out << ' ' << count << " |";
        out << '\n';
    }
}

void write_confidence(std::ostream& out, const model::ConfidenceTable& table) {
    out << "| i \\ j |";
    for (const music::Chord c : music::kAllChords)
        out << ' ' << music::name(c) << " |";
    out << " ψ_i | substitutes accepted |\n|---|";
    for (std::size_t c = 0; c <= music::kAllChords.size() + 1; ++c)
        out << "---:|";
    out << '\n';
    for (std::size_t i = 0; i < music::kAllChords.size(); ++i) {
        out << "| " << music::name(music::kAllChords[i]) << " |";
        int accepted_count = 0;
        for (std::size_t j = 0; j < music::kAllChords.size(); ++j) {
            const bool accepted =
                i != j && table.accepts(music::kAllChords[i], music::kAllChords[j]);
            accepted_count += accepted ? 1 : 0;
            out << ' ' << (accepted ? "**" : "") << fixed(table.confidence[i][j], 3)
                << (accepted ? "**" : "") << " |";
        }
        out << ' ' << fixed(table.threshold[i], 3) << " | " << accepted_count << " of 6 |\n";
    }
}

#ifdef DUET_HAVE_PLOTS
void draw_png(const std::filesystem::path& path, const model::ConfusionMatrix& confusion,
              const std::string& title) {
    const QImage image = ui::draw_confusion_matrix(confusion, QString::fromStdString(title));
    if (!image.save(QString::fromStdString(path.string()), "PNG"))
        throw std::runtime_error("eval: cannot write " + path.string());
}
#endif

/// What the report is computed from: the three example sets, how they were made, their classes.
void write_data(std::ostream& out, const data::ExampleSets& sets) {
    const data::ChordPairStats& p = sets.pair_stats;
    const data::BarExampleStats& b = sets.bar_stats;
    out << "Algorithm 1 over the PIANO tracks: " << p.onset_groups << " onset groups, "
        << p.triad_groups << " holding a white-key triad, " << p.restrikes
        << " re-strikes merged into the pair before, " << p.silent_melody
        << " dropped for a silent melody: **" << p.pairs
        << " pairs** (the paper reports 12,342 from rules it does not give in full; ours are "
           "stated in core/data/chord_pairs.hpp). Annotated chords (`chord_midi.txt`) per "
           "reduction:";
    for (int r = 0; r < data::kChordReductionCount; ++r)
        out << (r == 0 ? " " : ", ") << data::name(static_cast<data::ChordReduction>(r)) << ' '
            << sets.reductions[static_cast<std::size_t>(r)];
    out << "; only triads (sevenths and inversions reduced to them) become labels. Bars from the "
           "downbeat annotations: "
        << b.bars << ", of which " << b.irregular_bars << " not of 4 beats and "
        << b.unlabelled_bars
        << " without a chord of the vocabulary; all-rest melodies dropped: " << b.silent_same_bar
        << " same-bar, " << b.silent_next_bar << " next-bar.\n\n";
    out << "| task | examples |";
    for (const music::Chord c : music::kAllChords)
        out << ' ' << music::name(c) << " |";
    out << "\n|---|---:|";
    for (std::size_t c = 0; c < music::kAllChords.size(); ++c)
        out << "---:|";
    out << '\n';
    for (int task = 0; task < 3; ++task) {
        const auto& examples = task_examples(sets, task);
        const data::ChordHistogram counts = data::histogram(examples);
        out << "| " << kTasks[static_cast<std::size_t>(task)] << " | " << examples.size() << " |";
        for (const std::size_t n : counts)
            out << ' ' << n << " ("
                << fixed(100.0 * static_cast<double>(n) /
                             static_cast<double>(std::max<std::size_t>(1, examples.size())),
                         1)
                << " %) |";
        out << '\n';
    }
    out << '\n';
}

/// Pulls every `--NAME VALUE` of a repeatable option out of argv.
std::vector<std::string> take_repeated(std::vector<char*>& argv, std::string_view option) {
    std::vector<std::string> values;
    std::vector<char*> rest;
    for (std::size_t i = 0; i < argv.size(); ++i) {
        if (argv[i] == option) {
            if (i + 1 >= argv.size())
                throw UsageError("eval: " + std::string(option) + " needs a value");
            values.emplace_back(argv[++i]);
        } else {
            rest.push_back(argv[i]);
        }
    }
    argv = rest;
    return values;
}

std::string quote_log(const std::filesystem::path& path) {
    std::ifstream in(path);
    if (!in)
        throw std::runtime_error("eval: cannot read the training log " + path.string());
    std::vector<std::string> lines;
    for (std::string line; std::getline(in, line);)
        lines.push_back(line);
    std::ostringstream out;
    out << "```\n";
    for (std::size_t i = 0; i < lines.size(); ++i)
        if (i < 3 || i + 3 >= lines.size())
            out << lines[i] << '\n';
        else if (i == 3)
            out << "...\n";
    out << "```\n";
    return out.str();
}

int evaluate_models(std::span<char* const> raw) {
    std::vector<char*> argv(raw.begin(), raw.end());
    const std::vector<std::string> model_files = take_repeated(argv, "--model");
    const std::vector<std::string> logs = take_repeated(argv, "--train-log");
    const Args args(argv, {"--pop909", "-o", "--output"}, {"--help", "-h"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    const auto root = args.value("--pop909");
    const auto output = args.value("-o") ? args.value("-o") : args.value("--output");
    if (!root || !output || !args.positional().empty())
        throw UsageError(std::string("eval needs --pop909 DIR and -o FILE\n\n") + kUsage);

    std::vector<std::pair<std::string, std::shared_ptr<model::LstmChordModel>>> lstms;
    for (const std::string& file : model_files)
        lstms.emplace_back(
            std::filesystem::path(file).stem().string(),
            std::make_shared<model::LstmChordModel>(model::LstmChordModel::load(file)));

    const data::Pop909 set = data::load_pop909(*root);
    const data::ExampleSets sets = data::build_example_sets(set.songs);
    const std::filesystem::path report_path(*output);

#ifdef DUET_HAVE_PLOTS
    const OffscreenQt qt;
#endif

    std::ostringstream summary;
    std::ostringstream details;
    std::ostringstream tables;
    const char* const columns = "| strict % | mean recall % | refined % | top-2 % | "
                                "note-in-chord % | entropy bits | coverage |";
    const char* const alignment = "---:|---:|---:|---:|---:|---:|---:|";
    summary << "| split | task | predictor | test n " << columns << "\n|---|---|---|---:|"
            << alignment << '\n';
    std::vector<Row> product_rows;
    double majority_refined_low = 1.0;
    double majority_refined_high = 0.0;
    for (int split = 0; split < 2; ++split) {
        const data::Split pair_split = split_of(sets.chord_pairs, split);
        const model::ConfidenceTable table =
            training_confidence(sets.chord_pairs, pair_split.train);
        tables << "### Confidence table, split by " << kSplits[static_cast<std::size_t>(split)]
               << " (training pairs)\n\n";
        write_confidence(tables, table);
        tables << '\n';
        for (int task = 0; task < 3; ++task) {
            const auto& examples = task_examples(sets, task);
            const data::Split parts = split_of(examples, split);
            const model::ChordProbabilities prior = majority_of(examples, parts.train);
            std::vector<Predictor> predictors;
            predictors.push_back(
                {"majority class", [prior](const data::Example&) {
                     model::ChordProbabilities p{};
                     p[static_cast<std::size_t>(music::index(model::most_likely(prior)))] = 1.0F;
                     // The runner-up for top-2 is the second most common class.
                     model::ChordProbabilities rest = prior;
                     rest[static_cast<std::size_t>(music::index(model::most_likely(prior)))] = 0.0F;
                     p[static_cast<std::size_t>(music::index(model::most_likely(rest)))] = 0.5F;
                     return p;
                 }});
            auto template_model = std::make_shared<model::TemplateChordModel>();
            predictors.push_back({"template", [template_model](const data::Example& e) {
                                      return template_model->predict(e.melody, e.previous_chord);
                                  }});
            for (const auto& [name, lstm] : lstms)
                predictors.push_back({name, [model = lstm](const data::Example& e) {
                                          return model->predict(e.melody, e.previous_chord);
                                      }});
            const std::string split_name = kSplits[static_cast<std::size_t>(split)];
            const std::string task_name = kTasks[static_cast<std::size_t>(task)];
            details << "### " << task_name << ", split by " << split_name << " (test "
                    << parts.test.size() << " examples)\n\n";
            details << "| predictor |";
            for (const music::Chord c : music::kAllChords)
                details << " recall " << music::name(c) << " % |";
            details << "\n|---|";
            for (std::size_t c = 0; c < music::kAllChords.size(); ++c)
                details << "---:|";
            details << '\n';
            std::vector<Row> rows;
            for (const Predictor& predictor : predictors) {
                Row row{predictor.name, {}, 0.0};
                for (const std::size_t i : parts.test)
                    row.scores.add(examples[i].target, predictor.predict(examples[i]),
                                   examples[i].melody);
                row.refined = model::refined_accuracy(row.scores.confusion, table);
                summary << "| " << split_name << " | " << task_name << " | " << row.predictor
                        << " | " << model::total(row.scores.confusion) << score_cells(row) << '\n';
                if (row.predictor == "majority class") {
                    majority_refined_low = std::min(majority_refined_low, row.refined);
                    majority_refined_high = std::max(majority_refined_high, row.refined);
                }
                details << "| " << row.predictor << " |";
                for (const double recall : model::per_class_recall(row.scores.confusion))
                    details << ' ' << percent(recall) << " |";
                details << '\n';
                rows.push_back(row);
            }
            details << '\n';
            // The paper's protocol and the product's task get their confusion matrices.
            const bool headline = (task == 0 && split == 0) || (task == 2 && split == 1);
            if (task == 2 && split == 1)
                product_rows = rows;
            for (const Row& row : rows) {
                if (!headline)
                    break;
                details << "Confusion, " << row.predictor << ":\n\n";
                write_matrix(details, row.scores.confusion);
                details << '\n';
#ifdef DUET_HAVE_PLOTS
                if (row.predictor != "majority class") {
                    std::string stem = row.predictor + "-" + task_name + "-" + split_name;
                    std::replace(stem.begin(), stem.end(), ' ', '-');
                    const auto png = report_path.parent_path() / ("confusion-" + stem + ".png");
                    draw_png(png, row.scores.confusion,
                             row.predictor + ", " + task_name + ", split by " + split_name);
                    details << "![confusion " << stem << "](" << png.filename().string() << ")\n\n";
                }
#endif
            }
            std::printf("scored %s / %s\n", split_name.c_str(), task_name.c_str());
            std::fflush(stdout);
        }
    }

    // The judge's block at the top of an existing report stays (duet-cli judge writes it).
    const std::string judged = judge_block(read_report(report_path));
    std::ostringstream out;
    out << "# Chord model report\n\n"
        << (judged.empty() ? "" : judged + "\n")
        << "Generated by `duet-cli eval`; every figure below comes from that one command (see "
           "Reproduction). Songs: "
        << set.songs.size() << " loaded, " << set.skipped.size()
        << " skipped. Splits 8:1:1, seed 909; all figures are on the test part.\n\n"
        << "## The product's task: next bar, split by song\n\n"
        << "Chord of bar p from the melody and chord of bar p−1 (Eq. 12), no test song seen in "
           "training: what the accompanist does at every bar line. Best strict accuracy first.\n\n"
        << "| predictor " << columns << "\n|---|" << alignment << '\n';
    std::stable_sort(product_rows.begin(), product_rows.end(), [](const Row& a, const Row& b) {
        return model::strict_accuracy(a.scores.confusion) >
               model::strict_accuracy(b.scores.confusion);
    });
    for (const Row& row : product_rows)
        out << "| " << row.predictor << score_cells(row) << '\n';
    out << "\n## Data\n\n";
    write_data(out, sets);
    out << "## Summary\n\n"
        << summary.str() << '\n'
        << "## Refined accuracy: what is implemented\n\n"
        << "Algorithm 2's directional confidence, computed from the **training** Algorithm-1 "
           "pairs of the same split: the pairs are grouped by (song, annotated bar of the "
           "chord's onset); each group is the set of chord classes found in that bar. "
           "confidence(i→j) = (groups holding i and j) / (groups holding i), i.e. the "
           "conditional distribution of the chords that share a bar with i. Row i's threshold "
           "is ψ_i = min_j P + ξ (max_j P − min_j P) over j ≠ i with ξ = 0.19. A prediction j "
           "for truth i counts as correct if j = i, or confidence(i→j) > 0 and ≥ ψ_i (a "
           "substitute never seen with i is not accepted even where ψ_i is 0). The same table "
           "scores all three tasks of that split. The paper's Table IV numbers were not "
           "available to this project, so no column uses them.\n\n"
        << "Accepted substitutes are in bold:\n\n"
        << tables.str()
        << "**Where it flatters.** On POP909 it flatters almost everywhere: every row accepts most "
           "of "
           "its 6 substitutes (last column), because Bdim rarely shares a bar with anything, so "
           "min P is about 0 and ψ_i falls to about a fifth of the row's largest confidence. "
           "The majority-class baseline, which always answers one chord, reaches "
        << percent(majority_refined_low) << "–" << percent(majority_refined_high)
        << " % refined accuracy across the six task/split tables, so the refined figure does not "
           "separate good models from bad ones "
           "here; read strict and top-2 accuracy instead. More generally: ψ sits at 19 % of the "
           "way from the row's smallest to its largest "
           "confidence, so every substitute that shares a bar with i at least modestly often is "
           "accepted; a row whose off-diagonal entries are all similar accepts nearly every "
           "chord, and the refined figure then says little. Compare strict accuracy and the "
           "baselines, which the same table also flatters.\n\n"
        << "Each LSTM is fair only on the split it was trained with: a model trained on the "
           "example split has seen (other bars of) the song-split test songs, and vice versa.\n\n"
        << "Note-in-chord ratio: share of the example's sounding melody steps whose pitch class "
           "is a note of the predicted chord (for next-bar examples that melody is bar p−1, the "
           "model's input). Entropy: of the histogram of predicted classes, bits (max "
           "log2 7 = 2.81). Coverage: classes predicted at least once. The majority baseline "
           "predicts the training part's most common class (its top-2 adds the second most "
           "common); the template baseline scores each chord by the melody steps in it.\n\n"
        << "Mean recall: the mean of the per-class recalls over the classes present in the test "
           "part (balanced accuracy; answering one class always scores 1/k of k classes).\n\n"
        << "## Per-class recall and confusion matrices\n\n"
        << "Confusion matrices are given for the paper's protocol (pairs, split by example) and "
           "the product's task (next bar, split by song).\n\n"
        << details.str();
    out << "## Training\n\n";
    for (const std::string& log : logs)
        out << "`" << std::filesystem::path(log).filename().string() << "`:\n\n"
            << quote_log(log) << '\n';
    out << "## Reproduction\n\n```\n./run build\nduet-cli eval --pop909 \"$DUET_POP909_DIR\"";
    for (const std::string& file : model_files)
        out << " --model " << file;
    for (const std::string& log : logs)
        out << " --train-log " << log;
    out << " -o " << *output << "\n```\n";
    write_report(report_path, out.str());
    std::printf("wrote %s\n", report_path.c_str());
    return 0;
}

const Registration registration{
    {"eval", "score chord baselines and models on POP909 and write the report", evaluate_models}};

} // namespace

} // namespace duet::cli
