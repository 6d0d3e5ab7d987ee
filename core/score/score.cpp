#include "score/score.hpp"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace duet::score {

ScoreError::ScoreError(const std::string& source, int line, const std::string& problem)
    : std::runtime_error(source + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                         problem) {}

namespace {

constexpr double kBarTolerance = 1e-9;
constexpr double kMaxBeats = 1e6; // a score longer than this is a mistake, not music

struct Parser {
    const std::string& source;
    int line = 0;
    Score score;
    double beat = 0.0;      // position of the next note, in beats
    double bar_start = 0.0; // beat of the last bar line
    int velocity = 90;
    int chord_bars = 0;                               // bars the `chords` lines have filled
    std::vector<std::optional<music::Chord>> pending; // the chords of the bar being written

    [[noreturn]] void fail(const std::string& problem) const {
        throw ScoreError(source, line, problem);
    }

    double parse_number(std::string_view text, const char* what) const {
        auto parse_plain = [&](std::string_view t) {
            double v = 0.0;
            auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
            if (ec != std::errc() || ptr != t.data() + t.size() || !std::isfinite(v))
                fail(std::string(what) + " '" + std::string(text) + "' is not a number");
            return v;
        };
        if (const auto slash = text.find('/'); slash != std::string_view::npos) {
            const double num = parse_plain(text.substr(0, slash));
            const double den = parse_plain(text.substr(slash + 1));
            if (den == 0.0)
                fail(std::string(what) + " '" + std::string(text) + "' divides by zero");
            return num / den;
        }
        return parse_plain(text);
    }

    int parse_pitch(std::string_view name) const {
        static constexpr int kNatural[] = {9, 11, 0, 2, 4, 5, 7}; // A B C D E F G
        if (name.empty() || name[0] < 'A' || name[0] > 'G')
            fail("'" + std::string(name) + "' is not a note (expected e.g. C4, F#3, Bb5 or r)");
        int pc = kNatural[name[0] - 'A'];
        std::size_t i = 1;
        if (i < name.size() && (name[i] == '#' || name[i] == 'b')) {
            pc += name[i] == '#' ? 1 : -1;
            ++i;
        }
        int octave = 0;
        const auto digits = name.substr(i);
        auto [ptr, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), octave);
        if (digits.empty() || ec != std::errc() || ptr != digits.data() + digits.size())
            fail("'" + std::string(name) + "' has no octave number (C4 is middle C)");
        // The octave first: (octave + 1) * 12 of a long number overflows an int.
        const int pitch = octave >= -1 && octave <= 10 ? (octave + 1) * 12 + pc : -1;
        if (pitch < 0 || pitch > 127)
            fail("'" + std::string(name) + "' is outside the MIDI range C-1 .. G9");
        return pitch;
    }

    double bar_beats() const {
        return score.beats_per_bar * 4.0 / static_cast<double>(score.beat_unit);
    }

    void add(std::string_view what, std::string_view length_text) {
        const double length = parse_number(length_text, "length");
        if (!(length > 0.0))
            fail("length '" + std::string(length_text) + "' must be positive");
        if (beat + length > kMaxBeats)
            fail("the score is longer than " + std::to_string(static_cast<long>(kMaxBeats)) +
                 " beats");
        if (what != "r") {
            const double seconds_per_beat = 60.0 / score.bpm;
            midi::Note note;
            note.pitch = static_cast<std::uint8_t>(parse_pitch(what));
            note.velocity = static_cast<std::uint8_t>(velocity);
            note.on = beat * seconds_per_beat;
            note.off = (beat + length) * seconds_per_beat;
            score.notes.push_back(note);
        }
        beat += length;
    }

    void bar_check() {
        const double filled = beat - bar_start;
        if (std::abs(filled - bar_beats()) > kBarTolerance) {
            std::ostringstream msg;
            msg << "bar check: this bar holds " << filled << " beats, the meter needs "
                << bar_beats();
            fail(msg.str());
        }
        bar_start = beat;
    }

    void close_chord_bar() {
        if (pending.empty())
            fail("a bar of chords holds at least one chord or '-'");
        const double length = bar_beats() / static_cast<double>(pending.size());
        for (std::size_t i = 0; i < pending.size(); ++i) {
            const double start = chord_bars * bar_beats() + i * length;
            score.chords.push_back({start, start + length, pending[i]});
        }
        pending.clear();
        ++chord_bars;
    }

    void header(std::string_view keyword, std::string_view rest) {
        if (!score.notes.empty() || beat > 0.0)
            fail("'" + std::string(keyword) + "' must come before the first note");
        if (keyword == "title") {
            score.title = rest;
        } else if (keyword == "source") {
            score.source = rest;
        } else if (keyword == "tempo") {
            score.bpm = parse_number(rest, "tempo");
            if (!(score.bpm >= 20.0 && score.bpm <= 400.0))
                fail("tempo must be within 20 .. 400 beats per minute");
        } else if (keyword == "meter") {
            const auto slash = rest.find('/');
            if (slash == std::string_view::npos)
                fail("meter must look like 4/4");
            const double top = parse_number(rest.substr(0, slash), "meter");
            const double bottom = parse_number(rest.substr(slash + 1), "meter");
            if (top < 1 || top > 32 || top != std::floor(top) ||
                (bottom != 1 && bottom != 2 && bottom != 4 && bottom != 8 && bottom != 16))
                fail("meter '" + std::string(rest) + "' is not a time signature");
            score.beats_per_bar = static_cast<int>(top);
            score.beat_unit = static_cast<int>(bottom);
        }
    }

    void statement(std::string_view text) {
        std::istringstream words{std::string(text)};
        std::string word;
        words >> word;
        if (word == "title" || word == "source" || word == "tempo" || word == "meter") {
            std::string rest;
            std::getline(words, rest);
            const auto first = rest.find_first_not_of(" \t");
            header(word, first == std::string::npos ? std::string_view()
                                                    : std::string_view(rest).substr(first));
            return;
        }
        if (word == "chords") {
            while (words >> word) {
                if (word == "|") {
                    close_chord_bar();
                } else if (word == "-") {
                    pending.push_back(std::nullopt);
                } else if (const auto chord = music::chord_from_name(word)) {
                    pending.push_back(chord);
                } else {
                    fail("'" + word +
                         "' is not a chord of the vocabulary (C Dm Em F G Am Bdim, "
                         "or - for none)");
                }
                if (pending.size() > 4)
                    fail("a bar holds at most four chords");
            }
            return;
        }
        if (word == "velocity") {
            std::string value;
            words >> value;
            const double v = parse_number(value, "velocity");
            if (v < 1 || v > 127 || v != std::floor(v))
                fail("velocity must be a whole number 1 .. 127");
            velocity = static_cast<int>(v);
            return;
        }
        do {
            if (word == "|") {
                bar_check();
                continue;
            }
            std::string length;
            if (!(words >> length) || length == "|")
                fail("note '" + word + "' has no length");
            add(word, length);
        } while (words >> word);
    }
};

// '#' starts a comment at the start of a line or after white space; elsewhere it is a sharp (F#4).
std::string_view strip_comment(std::string_view line) {
    for (std::size_t i = 0; i < line.size(); ++i)
        if (line[i] == '#' && (i == 0 || line[i - 1] == ' ' || line[i - 1] == '\t'))
            return line.substr(0, i);
    return line;
}

} // namespace

Score parse(std::string_view text, const std::string& source) {
    Parser p{source, 0, {}, 0.0, 0.0, 90, 0, {}};
    std::size_t pos = 0;
    while (pos <= text.size()) {
        const auto end = std::min(text.find('\n', pos), text.size());
        std::string_view line = text.substr(pos, end - pos);
        ++p.line;
        line = strip_comment(line);
        if (line.find_first_not_of(" \t\r") != std::string_view::npos)
            p.statement(line);
        pos = end + 1;
    }
    if (p.score.notes.empty())
        throw ScoreError(source, 0, "the score has no notes");
    if (!p.pending.empty())
        throw ScoreError(source, p.line, "the last bar of chords has no closing '|'");
    if (!p.score.chords.empty() && p.score.chords.back().end > p.beat + kBarTolerance)
        throw ScoreError(source, 0, "the chords run on past the melody's last bar");
    p.score.length_beats = p.beat;
    return p.score;
}

Score read_file(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec))
        throw ScoreError(path, 0, "is a folder, not a score file");
    std::ifstream in(path, std::ios::binary);
    if (!in)
        throw ScoreError(path, 0, "cannot open the file");
    std::ostringstream text;
    text << in.rdbuf();
    return parse(text.str(), path);
}

} // namespace duet::score
