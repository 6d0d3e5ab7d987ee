// The keyboard file: round trips, and a clear KeyboardFileError for every kind of corruption.
#include "robot/keyboard_file.hpp"
#include "support/paths.hpp"
#include "ur5.hpp"

#include <fstream>
#include <nlohmann/json.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace duet::robot {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

KeyboardCalibration sample() {
    KeyboardCalibration c;
    c.reference_pose = test::hands_down_pose();
    c.reference_pose(5) = 0.1234567890123456789;
    c.geometry.white_key_width = 0.0231;
    c.geometry.sounding_depth = 0.0055;
    c.reference_chord = music::Chord::Am;
    c.reference_root_note = 57;
    c.chord_roots = {2, 3, 4, 5, -1, 0, 1}; // C D E F G A B above A3
    return c;
}

void expect_equal(const KeyboardCalibration& a, const KeyboardCalibration& b) {
    EXPECT_EQ(a.geometry.white_key_width, b.geometry.white_key_width);
    EXPECT_EQ(a.geometry.key_top_height, b.geometry.key_top_height);
    EXPECT_EQ(a.geometry.key_depth, b.geometry.key_depth);
    EXPECT_EQ(a.geometry.sounding_depth, b.geometry.sounding_depth);
    EXPECT_EQ(a.reference_chord, b.reference_chord);
    EXPECT_EQ(a.reference_root_note, b.reference_root_note);
    EXPECT_EQ(a.reference_pose, b.reference_pose); // exactly: JSON numbers round-trip doubles
    EXPECT_EQ(a.chord_roots, b.chord_roots);
}

std::string keyboard_problem(const std::string& text) {
    try {
        parse_keyboard(text, "k.json");
    } catch (const KeyboardFileError& e) {
        EXPECT_EQ(e.source(), "k.json");
        return e.problem();
    }
    return {};
}

/// The sample's JSON with one edit applied.
template <typename Edit>
std::string edited(Edit edit) {
    json j = json::parse(serialize_keyboard(sample()));
    edit(j);
    return j.dump();
}

std::filesystem::path scratch(const std::string& name) {
    const auto dir = duet::test::binary_dir() / "robot_test_scratch";
    std::filesystem::create_directories(dir);
    return dir / name;
}

TEST(KeyboardFile, RoundTripsThroughText) {
    expect_equal(parse_keyboard(serialize_keyboard(sample()), "k.json"), sample());
    expect_equal(parse_keyboard(serialize_keyboard(KeyboardCalibration{}), "k.json"),
                 KeyboardCalibration{});
}

TEST(KeyboardFile, TextIsTheDocumentedFormat) {
    const json j = json::parse(serialize_keyboard(KeyboardCalibration{}));
    EXPECT_EQ(j["format"], "duet-keyboard");
    EXPECT_EQ(j["version"], 1);
    EXPECT_EQ(j["white_key_width"], 0.0235);
    EXPECT_EQ(j["reference"]["chord"], "C");
    EXPECT_EQ(j["reference"]["root_note"], 60);
    EXPECT_EQ(j["reference"]["joints"].size(), 6u);
    EXPECT_EQ(j["chord_roots"]["G"], -3);
    EXPECT_EQ(j["chord_roots"]["F"], 3);
}

TEST(KeyboardFile, RoundTripsThroughAFile) {
    const auto path = scratch("keyboard.json");
    write_keyboard_file(path, sample());
    expect_equal(read_keyboard_file(path), sample());
    EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));
}

TEST(KeyboardFile, NotJson) {
    EXPECT_THAT(keyboard_problem(""), HasSubstr("not JSON"));
    EXPECT_THAT(keyboard_problem("{\"format\": \"duet-keyboard\", "), HasSubstr("not JSON"));
    EXPECT_THAT(keyboard_problem("{\"white_key_width\": NaN}"), HasSubstr("not JSON"));
    EXPECT_THAT(keyboard_problem("\x89PNG\r\n"), HasSubstr("not JSON"));
    EXPECT_EQ(keyboard_problem("[1, 2, 3]"), "not a JSON object");
}

TEST(KeyboardFile, WrongFormatOrVersion) {
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["format"] = "duet-model"; })),
              "\"format\" is not \"duet-keyboard\"");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["version"] = 2; })),
              "unsupported version 2 (this Duet reads version 1)");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j.erase("version"); })),
              "the file misses \"version\"");
}

TEST(KeyboardFile, MissingUnknownOrMistypedFields) {
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j.erase("key_depth"); })),
              "the file misses \"key_depth\"");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["key_dept"] = 0.1; })),
              "the file has an unknown field \"key_dept\"");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["sounding_depth"] = "6 mm"; })),
              "\"sounding_depth\" is not a number");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["reference"] = 3; })),
              "\"reference\" is not an object");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["reference"]["joints"].erase(5); })),
              "reference joints must be an array of 6 numbers");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["reference"]["joints"][2] = nullptr; })),
              "reference joint 3 is not a number");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["reference"]["chord"] = "E7"; })),
              "reference chord \"E7\" is not one of C Dm Em F G Am Bdim");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["reference"]["root_note"] = 57.5; })),
              "reference root_note is not an integer");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["chord_roots"]["Cm"] = 0; })),
              "\"chord_roots\" has an unknown chord \"Cm\"");
    EXPECT_EQ(keyboard_problem(edited([](json& j) { j["chord_roots"].erase("Bdim"); })),
              "\"chord_roots\" misses \"Bdim\"");
}

TEST(KeyboardFile, ValuesThatDescribeNoKeyboard) {
    EXPECT_THAT(keyboard_problem(edited([](json& j) { j["white_key_width"] = -0.0235; })),
                HasSubstr("finite and positive"));
    EXPECT_THAT(keyboard_problem(edited([](json& j) { j["sounding_depth"] = 0.02; })),
                HasSubstr("is not inside the key dip"));
    EXPECT_THAT(keyboard_problem(edited([](json& j) { j["reference"]["root_note"] = 58; })),
                HasSubstr("is not a white key"));
    EXPECT_THAT(keyboard_problem(edited([](json& j) { j["chord_roots"]["G"] = 5; })),
                HasSubstr("does not put its root under the little finger"));
    std::string huge = serialize_keyboard(sample());
    huge.replace(huge.find("0.0231"), 6, "1e999");
    EXPECT_FALSE(keyboard_problem(huge).empty());
}

TEST(KeyboardFile, FilesThatCannotBeRead) {
    EXPECT_THROW(read_keyboard_file(scratch("absent.json")), KeyboardFileError);
    const auto big = scratch("big.json");
    {
        std::ofstream out(big);
        out << std::string(70 * 1024, ' ');
    }
    try {
        read_keyboard_file(big);
        FAIL();
    } catch (const KeyboardFileError& e) {
        EXPECT_THAT(e.problem(), HasSubstr("more than a keyboard file's 64 KiB"));
    }
    KeyboardCalibration bad = sample();
    bad.geometry.sounding_depth = 1.0;
    EXPECT_THROW(write_keyboard_file(scratch("bad.json"), bad), KeyboardFileError);
    EXPECT_FALSE(std::filesystem::exists(scratch("bad.json")));
}

} // namespace
} // namespace duet::robot
