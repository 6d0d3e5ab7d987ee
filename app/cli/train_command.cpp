// duet-train: train the chord LSTM on POP909 with LibTorch and export it as a model file. Its own
// program (and package), built only with DUET_BUILD_TRAINING, so that duet and duet-cli do not
// depend on LibTorch.
#include "args.hpp"
#include "command.hpp"
#include "data/pop909.hpp"
#include "data/split.hpp"
#include "model/lstm_weights.hpp"
#include "pop909_args.hpp"
#include "train/trainer.hpp"
#include "train/training_example.hpp"
#include "train/weight_transfer.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

namespace duet::cli {

namespace {

constexpr const char* kUsage =
    R"(usage: duet-train --pop909 DIR --task TASK --split SPLIT -o FILE [options]

Trains the chord LSTM (one-hot tokens -> stacked LSTM -> dense(7)) on POP909 with Adam (lr 1e-3,
batch 256) and cross-entropy, keeps the epoch with the lowest validation loss and writes it in the
model file format (docs/model-format.md).

  --pop909 DIR          the data set (required)
  --task TASK           pairs (Algorithm 1), same-bar or next-bar (Eq. 12) (required)
  --split SPLIT         example (the paper's protocol) or song (no song in two parts) (required)
  -o, --output FILE     the model file to write (required)
  --previous-chord      feed the previous bar's chord as an input feature
  --hidden N            LSTM units per layer (default 80)
  --layers N            stacked LSTM layers (default 2)
  --dropout P           dropout between LSTM layers (default 0.2)
  --epochs N            at most N epochs (default 150)
  --patience N          stop after N epochs without a lower validation loss (default 15)
  --seed N              LibTorch and shuffling seed (default 1); the split seed stays 909
  --threads N           LibTorch threads (default 2)
  --songs N             load only songs 1..N (default: all 909), e.g. for a quick check
  --class-weights W     none (default), inverse (class c weighs n / (k n_c): every class counts
                        the same in the loss) or sqrt (the square root of that weight)

On transposition: every song is already in C (minor keys in A minor) with diatonic triads as
classes, so a chromatic transposition would leave the vocabulary and change the key; there is no
sound transposition augmentation, and none is offered.
)";

std::vector<train::TrainingExample> to_training(std::span<const data::Example> examples,
                                                std::span<const std::size_t> indices) {
    std::vector<train::TrainingExample> out;
    out.reserve(indices.size());
    for (const std::size_t i : indices)
        out.push_back({examples[i].melody, examples[i].target, examples[i].previous_chord});
    return out;
}

std::string format_seconds(double seconds) {
    const int total = static_cast<int>(std::lround(seconds));
    char text[32];
    std::snprintf(text, sizeof text, "%d:%02d", total / 60, total % 60);
    return text;
}

int train_model(std::span<char* const> argv) {
    const Args args(argv,
                    {"--pop909", "--task", "--split", "-o", "--output", "--hidden", "--layers",
                     "--dropout", "--epochs", "--patience", "--seed", "--threads",
                     "--class-weights", "--songs"},
                    {"--previous-chord", "--help", "-h"});
    if (args.has("--help") || args.has("-h")) {
        std::fputs(kUsage, stdout);
        return 0;
    }
    const auto root = args.value("--pop909");
    const auto task = args.value("--task");
    const auto split_name = args.value("--split");
    const auto output = args.value("-o") ? args.value("-o") : args.value("--output");
    if (!root || !task || !split_name || !output || !args.positional().empty())
        throw UsageError(std::string("train needs --pop909, --task, --split and -o\n\n") + kUsage);
    if (*task != "pairs" && *task != "same-bar" && *task != "next-bar")
        throw UsageError("train: --task must be pairs, same-bar or next-bar, not '" + *task + "'");
    if (*split_name != "example" && *split_name != "song")
        throw UsageError("train: --split must be example or song, not '" + *split_name + "'");

    train::TrainingOptions options;
    options.network.shape.hidden_size =
        static_cast<int>(args.number_or("--hidden", 80, 1, model::kMaxHiddenSize));
    options.network.shape.layers =
        static_cast<int>(args.number_or("--layers", 2, 1, model::kMaxLayers));
    options.network.shape.previous_chord_input = args.has("--previous-chord");
    options.network.dropout = args.number_or("--dropout", 0.2, 0.0, 0.9);
    options.max_epochs = static_cast<int>(args.number_or("--epochs", 150, 1, 10000));
    options.patience = static_cast<int>(args.number_or("--patience", 15, 1, 10000));
    options.seed = static_cast<std::uint64_t>(args.number_or("--seed", 1, 0, 1e15));
    options.threads = static_cast<int>(args.number_or("--threads", 2, 1, 64));
    const std::string weighting = args.value_or("--class-weights", "none");
    if (weighting == "inverse")
        options.class_weighting = train::ClassWeighting::inverse_frequency;
    else if (weighting == "sqrt")
        options.class_weighting = train::ClassWeighting::sqrt_inverse_frequency;
    else if (weighting != "none")
        throw UsageError("train: --class-weights must be none, inverse or sqrt, not '" + weighting +
                         "'");

    const auto started = std::chrono::steady_clock::now();
    const data::Pop909 set = data::load_pop909(*root, pop909_options(args));
    const data::ExampleSets sets = data::build_example_sets(set.songs);
    const std::vector<data::Example>& examples = *task == "pairs"      ? sets.chord_pairs
                                                 : *task == "same-bar" ? sets.same_bar
                                                                       : sets.next_bar;
    const data::Split split = *split_name == "example" ? data::split_by_example(examples.size())
                                                       : data::split_by_song(examples);
    const auto training = to_training(examples, split.train);
    const auto validation = to_training(examples, split.validation);
    std::printf("%zu songs, task %s, split by %s: %zu training, %zu validation examples\n",
                set.songs.size(), task->c_str(), split_name->c_str(), training.size(),
                validation.size());
    std::printf("network %d x %d%s, dropout %.2f, class weights %s, up to %d epochs, patience %d, "
                "seed %llu\n",
                options.network.shape.layers, options.network.shape.hidden_size,
                options.network.shape.previous_chord_input ? " + previous chord" : "",
                options.network.dropout, weighting.c_str(), options.max_epochs, options.patience,
                static_cast<unsigned long long>(options.seed));
    std::fflush(stdout);

    const train::TrainingResult result =
        train::train(training, validation, options, [](const train::EpochReport& report) {
            std::printf("epoch %4d  loss %.4f  val loss %.4f  val acc %6.2f%%  %5.1f s  "
                        "left <= %s%s\n",
                        report.epoch, report.train_loss, report.validation_loss,
                        100.0 * report.validation_accuracy, report.seconds,
                        format_seconds(report.estimated_seconds_left).c_str(),
                        report.improved ? "  *" : "");
            std::fflush(stdout);
        });
    train::ChordNet network = result.network;
    train::export_model(network, *output);
    const double total =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    std::printf("best epoch %d (val loss %.4f, val acc %.2f%%)%s; wrote %s\n", result.best_epoch,
                result.best_validation_loss, 100.0 * result.best_validation_accuracy,
                result.stopped_early ? ", stopped early" : "", output->c_str());
    std::printf("total time %s (%.1f s)\n", format_seconds(total).c_str(), total);
    return 0;
}

const Registration registration{
    {"train", "train the chord LSTM on POP909 and export a model file", train_model}};

} // namespace

} // namespace duet::cli
