// duet-train, run as a user runs it, on a small part of POP909: a tiny network for two epochs.
#include "cli_runner.hpp"
#include "data/pop909.hpp"
#include "model/lstm_chord_model.hpp"
#include "support/paths.hpp"

#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace duet {
namespace {

using test::read_text;
using test::run_program;

// Songs 1..30, the product's task: the training loss falls from the first epoch to the second,
// the progress lines say so, and the exported file loads with the shape asked for.
TEST(TrainCommand, TinyModelOnPop909LossFallsAndTheFileLoads) {
    const auto root = test::pop909_dir();
    if (root.empty() || data::pop909_songs_folder(root).empty())
        GTEST_SKIP() << "POP909 not found (set DUET_POP909_DIR); skipping the training run";
    const auto dir = test::binary_dir() / "train_command";
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    const auto model_file = dir / "tiny.duetlstm";
    const auto log = dir / "train.log";
    ASSERT_EQ(run_program(DUET_TRAIN,
                          "--pop909 " + root.string() +
                              " --songs 30 --task next-bar --split song --previous-chord "
                              "--hidden 12 --layers 2 --epochs 2 --threads 1 -o " +
                              model_file.string(),
                          log),
              0)
        << read_text(log);
    const std::string output = read_text(log);
    // "epoch    1  loss 1.9809  val loss ..." per epoch.
    std::vector<double> losses;
    std::istringstream lines(output);
    for (std::string line; std::getline(lines, line);) {
        int epoch = 0;
        double loss = 0.0;
        if (std::sscanf(line.c_str(), "epoch %d loss %lf", &epoch, &loss) == 2)
            losses.push_back(loss);
    }
    ASSERT_EQ(losses.size(), 2U) << output;
    EXPECT_LT(losses[1], losses[0]) << output;
    EXPECT_NE(output.find("wrote " + model_file.string()), std::string::npos) << output;

    const model::LstmChordModel lstm = model::LstmChordModel::load(model_file);
    EXPECT_EQ(lstm.weights().shape.hidden_size, 12);
    EXPECT_EQ(lstm.weights().shape.layers, 2);
    EXPECT_TRUE(lstm.weights().shape.previous_chord_input);
}

// duet-train is a program of one command: it takes the command's options directly, and says what
// is missing in its own name.
TEST(TrainCommand, TakesItsOptionsDirectlyAndNamesItselfInErrors) {
    const auto dir = test::binary_dir() / "train_command";
    std::filesystem::create_directories(dir);
    const auto log = dir / "usage.log";
    ASSERT_EQ(run_program(DUET_TRAIN, "--help", log), 0) << read_text(log);
    EXPECT_NE(read_text(log).find("usage: duet-train --pop909 DIR"), std::string::npos)
        << read_text(log);
    EXPECT_EQ(run_program(DUET_TRAIN, "--task pairs", log), 1);
    EXPECT_NE(read_text(log).find("duet-train: train needs --pop909"), std::string::npos)
        << read_text(log);
}

} // namespace
} // namespace duet
