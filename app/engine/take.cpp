#include "engine/take.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"
#include "accompany/offline.hpp"
#include "audio/wav_file.hpp"
#include "metrics/analysis.hpp"
#include "midi/midi_file.hpp"
#include "music/chord.hpp"
#include "synth/offline_render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>

namespace duet::engine {

namespace {

using json = nlohmann::ordered_json;

host::JackInstance& accompanist_of(Rehearsal& rehearsal) {
    if (!rehearsal.accompanist())
        throw std::logic_error("a take needs the session's accompanist");
    return *rehearsal.accompanist();
}

} // namespace

std::vector<midi::Note> notes_from(const std::vector<jack::MidiEvent>& events, jack_nframes_t start,
                                   double rate) {
    std::vector<accompany::TimedMessage> messages;
    for (const jack::MidiEvent& e : events) {
        const auto offset = static_cast<std::int32_t>(e.frame - start);
        messages.push_back({offset, e});
    }
    // to_notes skips nothing before 0 itself; shift so every frame is non-negative.
    std::int64_t earliest = 0;
    for (const auto& m : messages)
        earliest = std::min(earliest, m.frame);
    for (auto& m : messages)
        m.frame -= earliest;
    std::vector<midi::Note> notes = accompany::to_notes(messages, rate);
    const double shift = static_cast<double>(earliest) / rate;
    for (auto& n : notes) {
        n.on += shift;
        n.off += shift;
    }
    return notes;
}

std::size_t sounding_at_end(const std::vector<jack::MidiEvent>& events) {
    std::array<std::array<bool, 128>, 16> on{};
    for (const jack::MidiEvent& e : events) {
        const std::uint8_t type = e.bytes[0] & 0xF0;
        if (e.size < 3 || (type != 0x90 && type != 0x80))
            continue;
        on[e.bytes[0] & 0x0F][e.bytes[1] & 0x7F] = type == 0x90 && e.bytes[2] != 0;
    }
    std::size_t count = 0;
    for (const auto& channel : on)
        count += static_cast<std::size_t>(std::count(channel.begin(), channel.end(), true));
    return count;
}

namespace {

json metric(const metrics::Metric& m) {
    return m ? json(m.value()) : json(nullptr);
}

} // namespace

TakeRecorder::TakeRecorder(Rehearsal& rehearsal)
    : rehearsal_(rehearsal),
      melody_(1 << 16, "Duet Take Melody" + rehearsal.helper_suffix(), rehearsal.server_name()),
      chords_(1 << 16, "Duet Take Chords" + rehearsal.helper_suffix(), rehearsal.server_name()) {
    host::JackInstance& accompanist = accompanist_of(rehearsal);
    melody_in_ = accompanist.jack_port_name(plugins::accompanist::symbols::melody_in);
    rehearsal.ignore_client(melody_.client().name());
    rehearsal.ignore_client(chords_.client().name());
    follow_sources();
}

TakeRecorder::~TakeRecorder() = default;

void TakeRecorder::follow_sources() {
    if (!melody_.client().alive())
        return;
    // The partner is what the human hears and the meter measures (ArmLink).
    const std::string& partner = rehearsal_.arm_link().state().partner_port;
    if (partner != chords_source_) {
        if (!chords_source_.empty() &&
            chords_.client().connected(chords_source_, chords_.port_name()))
            chords_.client().disconnect(chords_source_, chords_.port_name());
        chords_source_ = partner;
        if (!chords_source_.empty())
            chords_.client().connect(chords_source_, chords_.port_name());
    }
    std::vector<std::string> now = melody_.client().connections_of(melody_in_);
    std::sort(now.begin(), now.end());
    if (now == melody_sources_)
        return;
    for (const std::string& gone : melody_sources_)
        if (!std::binary_search(now.begin(), now.end(), gone))
            melody_.client().disconnect(gone, melody_.port_name());
    for (const std::string& source : now)
        melody_.client().connect(source, melody_.port_name());
    melody_sources_ = std::move(now);
}

bool TakeRecorder::connected() const {
    auto& self = const_cast<TakeRecorder&>(*this);
    if (!chords_source_.empty() &&
        !self.chords_.client().connected(chords_source_, self.chords_.port_name()))
        return false;
    for (const std::string& source : melody_sources_)
        if (!self.melody_.client().connected(source, self.melody_.port_name()))
            return false;
    return true;
}

void TakeRecorder::poll() {
    try {
        follow_sources();
    } catch (const jack::JackError&) {
        // A source that vanished between the query and the connection: followed next time.
    }
    for (const auto& e : melody_.drain())
        melody_events_.push_back(e);
    for (const auto& e : chords_.drain())
        chord_events_.push_back(e);
}

void TakeRecorder::clear() {
    poll();
    melody_events_.clear();
    chord_events_.clear();
}

void TakeRecorder::notes(jack_nframes_t start, std::vector<midi::Note>& human,
                         std::vector<midi::Note>& partner) {
    poll();
    const double rate = melody_.client().sample_rate();
    human = notes_from(melody_events_, start, rate);
    partner = notes_from(chord_events_, start, rate);
}

void TakeRecorder::forget_before(jack_nframes_t frame) {
    poll();
    // Frame times wrap at 2^32: "before" is a negative signed distance.
    const auto earlier = [frame](const jack::MidiEvent& e) {
        return static_cast<std::int32_t>(e.frame - frame) < 0;
    };
    for (auto* events : {&melody_events_, &chord_events_})
        events->erase(std::remove_if(events->begin(), events->end(), earlier), events->end());
}

std::vector<std::pair<std::string, jack::ProcessTiming>> TakeRecorder::process_timings() const {
    return {{melody_.client().name(), melody_.client().process_timing()},
            {chords_.client().name(), chords_.client().process_timing()}};
}

RecordedTake TakeRecorder::take(jack_nframes_t start) {
    rehearsal_.poll(); // the plugins' latest messages
    RecordedTake take;
    take.sample_rate = melody_.client().sample_rate();
    take.start_frame = start;
    notes(start, take.melody, take.chords);
    take.still_sounding = sounding_at_end(melody_events_) + sounding_at_end(chord_events_);
    if (const host::JackInstance* meter = rehearsal_.meter())
        take.meter = Rehearsal::outputs(*meter);
    take.accompanist = Rehearsal::outputs(accompanist_of(rehearsal_));
    take.accompanist_controls = control_inputs(accompanist_of(rehearsal_));
    if (const host::JackInstance* robot = rehearsal_.robot())
        take.robot = Rehearsal::outputs(*robot);
    take.partner_source = chords_source_;
    take.partner = std::string(name(rehearsal_.arm_link().state().partner));
    if (rehearsal_.player()) {
        take.bpm = rehearsal_.melody_bpm();
        take.beats_per_bar = rehearsal_.beats_per_bar();
        take.melody_source = rehearsal_.melody_path().string();
    } else {
        // A live take: the grid is the accompanist's tempo prior and meter.
        const host::JackInstance& acc = accompanist_of(rehearsal_);
        take.bpm = acc.control(plugins::accompanist::symbols::tempo);
        take.beats_per_bar = static_cast<int>(
            std::lround(acc.control(plugins::accompanist::symbols::beats_per_bar)));
        for (const std::string& source : melody_sources_)
            take.melody_source += (take.melody_source.empty() ? "" : ", ") + source;
    }
    if (const SynthClient* synth = rehearsal_.synth())
        take.soundfont = synth->soundfont();
    // The meter's messages sent since the take began, with their times from its start.
    std::vector<plugins::meter::BarMessage> messages;
    for (plugins::meter::BarMessage m : rehearsal_.meter_messages()) {
        const auto since = static_cast<std::int32_t>(static_cast<jack_nframes_t>(m.frame) - start);
        if (since < 0)
            continue;
        m.frame = since;
        messages.push_back(m);
    }
    take.meter_bars = plugins::meter::latest_per_bar(messages);
    for (plugins::accompanist::BarDecision d : rehearsal_.accompanist_reports()) {
        const auto since = static_cast<std::int32_t>(static_cast<jack_nframes_t>(d.frame) - start);
        if (since < 0)
            continue;
        d.frame = since;
        take.accompanist_bars.push_back(d);
    }
    take.events_lost =
        melody_.overflowed() + melody_.rejected() + chords_.overflowed() + chords_.rejected();
    return take;
}

TakeFiles write_take(const RecordedTake& take, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    TakeFiles files{dir / "take.mid", dir / "take.json", {}};

    midi::Sequence sequence;
    sequence.tempo_map = {{0.0, take.bpm}};
    sequence.beats_per_bar = take.beats_per_bar;
    sequence.tracks.push_back({"Melody", take.melody, 0});
    sequence.tracks.push_back({"Accompaniment", take.chords, 0});
    midi::write_file(files.midi, sequence, take.bpm);

    // Chord strokes: the notes starting together (within 1 ms) make one stroke.
    json strokes = json::array();
    for (std::size_t i = 0; i < take.chords.size();) {
        json keys = json::array();
        const double on = take.chords[i].on;
        std::size_t j = i;
        for (; j < take.chords.size() && take.chords[j].on - on < 0.001; ++j)
            keys.push_back(take.chords[j].pitch);
        strokes.push_back({{"time", on}, {"keys", keys}});
        i = j;
    }

    metrics::AnalysisOptions options;
    // The bars the live meter measured: its grid follows the human, as the default analysis does.
    options.analyzer.grid = metrics::BarGrid::following(take.bpm, take.beats_per_bar);
    const metrics::TakeAnalysis a = metrics::analyze_take(take.melody, take.chords, options);
    json bars = json::array();
    for (const auto& bar : a.bars)
        bars.push_back({{"number", bar.number},
                        {"line", bar.line},
                        {"human_beat", metric(bar.human_beat)},
                        {"partner_beat", metric(bar.partner_beat)},
                        {"time_gap", metric(bar.time_gap)}});
    const metrics::Summary& s = a.summary;
    json analysis = {{"grid",
                      {{"bpm", take.bpm},
                       {"beats_per_bar", take.beats_per_bar},
                       {"anchor", "the human's first keystroke is beat 1 of bar 1"}}},
                     {"bars", s.bars},
                     {"bars_measured", s.bars_measured},
                     {"mean_time_gap", metric(s.mean_time_gap)},
                     {"mean_abs_time_gap", metric(s.mean_abs_time_gap)},
                     {"phase_locking", metric(s.phase_locking)},
                     {"mae", metric(s.mae)},
                     {"sae", metric(s.sae)},
                     {"entropy_bits", metric(s.entropy)},
                     {"per_bar", bars}};
    const auto by_symbol = [](const std::map<std::string, float>& values) {
        json out = json::object();
        for (const auto& [symbol, value] : values)
            out[symbol] = value;
        return out;
    };
    const auto optional = [](const std::optional<double>& v) {
        return v ? json(*v) : json(nullptr);
    };
    json accompanist_bars = json::array();
    for (const auto& d : take.accompanist_bars) {
        json probabilities = json::object();
        for (const music::Chord c : music::kAllChords)
            probabilities[std::string(music::name(c))] =
                d.probabilities[static_cast<std::size_t>(music::index(c))];
        const bool known = d.chord >= 0 && d.chord < music::kChordCount;
        const std::string chord =
            known ? std::string(music::name(music::kAllChords[static_cast<std::size_t>(d.chord)]))
                  : std::string();
        accompanist_bars.push_back(
            {{"number", d.number},
             {"played", d.played},
             {"chord", known ? json(chord) : json(nullptr)},
             {"probabilities", probabilities},
             {"strokes", d.strokes},
             {"tempo", d.tempo},
             {"decided", static_cast<double>(d.frame) / take.sample_rate},
             {"bar_line", static_cast<double>(d.frame + d.line_offset) / take.sample_rate},
             {"model", d.used_lstm ? "lstm" : "template"}});
    }
    json meter_bars = json::array();
    for (const auto& bar : take.meter_bars)
        meter_bars.push_back({{"number", bar.number},
                              {"sent", static_cast<double>(bar.frame) / take.sample_rate},
                              {"line", optional(bar.line)},
                              {"human_beat", optional(bar.human_beat)},
                              {"partner_beat", optional(bar.partner_beat)},
                              {"time_gap", optional(bar.time_gap)},
                              {"human_progression", optional(bar.human_progression)},
                              {"partner_progression", optional(bar.partner_progression)},
                              {"phase_difference", optional(bar.phase_difference)},
                              {"phase_locking", optional(bar.phase_locking)}});

    const json document = {
        {"source", take.melody_source},
        {"sample_rate", take.sample_rate},
        {"times", "seconds from the take's start (the player's start frame, or when recording "
                  "began)"},
        {"melody_notes", take.melody.size()},
        {"partner", {{"port", take.partner_source}, {"what", take.partner}}},
        {"chord_notes", take.chords.size()},
        {"events_lost", take.events_lost},
        {"strokes", strokes},
        {"analysis", analysis},
        {"meter", by_symbol(take.meter)},
        {"meter_bars", meter_bars},
        {"accompanist_bars", accompanist_bars},
        {"accompanist_outputs", by_symbol(take.accompanist)},
        {"accompanist_controls", by_symbol(take.accompanist_controls)},
        {"robot_outputs", by_symbol(take.robot)},
        {"note", "bars, strokes and gaps in analysis are measured from the recorded MIDI; "
                 "meter_bars and accompanist_bars are the plugins' own messages (chords in C, "
                 "the model's key)"}};
    std::ofstream out(files.json);
    out << document.dump(2) << "\n";
    out.close();
    if (!out)
        throw std::runtime_error(files.json.string() + ": cannot write the take");

    if (!take.soundfont.empty()) {
        const int rate = static_cast<int>(std::lround(take.sample_rate));
        const std::vector<float> samples = synth::render_offline(sequence, take.soundfont, rate);
        files.wav = dir / "take.wav";
        audio::write_wav(files.wav, samples, 2, rate);
    }
    return files;
}

} // namespace duet::engine
