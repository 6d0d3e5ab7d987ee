#include "accompanist.hpp"

#include "accompanist_uris.hpp"
#include "common/midi_input.hpp"
#include "midi/cue_lead.hpp"

#include <exception>
#include <span>

#include <lv2/atom/atom.h>
#include <lv2/log/logger.h>
#include <lv2/midi/midi.h>

namespace duet::plugins::accompanist {

namespace {

LV2_URID map_uri(const LV2_URID_Map& map, const char* uri) {
    return map.map(map.handle, uri);
}

std::unique_ptr<model::LstmChordModel> load_lstm(const std::filesystem::path& file,
                                                 const LV2_URID_Map& map, LV2_Log_Log* log) {
    try {
        return std::make_unique<model::LstmChordModel>(model::LstmChordModel::load(file));
    } catch (const std::bad_alloc&) {
        throw;
    } catch (const std::exception& error) {
        LV2_Log_Logger logger;
        lv2_log_logger_init(&logger, const_cast<LV2_URID_Map*>(&map), log);
        lv2_log_error(&logger,
                      "Duet Accompanist: cannot load the chord model: %s; playing the template "
                      "baseline instead\n",
                      error.what());
        return nullptr;
    }
}

} // namespace

Accompanist::Accompanist(double sample_rate, const std::filesystem::path& bundle,
                         const LV2_URID_Map& map, LV2_Log_Log* log)
    : atom_sequence_(map_uri(map, LV2_ATOM__Sequence)),
      midi_event_(map_uri(map, LV2_MIDI__MidiEvent)), state_urids_(map),
      lstm_(load_lstm(bundle / model_file, map, log)),
      engine_(sample_rate, accompany::Settings{}, lstm_.get()), applied_(engine_.settings()),
      saved_model_(static_cast<int>(applied_.model)), saved_key_(accompany::key_code(applied_.key)),
      chords_out_(map), cue_out_(map), reports_out_(map) {}

void Accompanist::connect(std::uint32_t port, void* data) noexcept {
    if (port < port_count)
        ports_[port] = data;
}

ControlInputs Accompanist::read_controls() const noexcept {
    ControlInputs c;
    const auto read = [this](PortIndex port, float& value) {
        if (const auto* in = static_cast<const float*>(ports_[port]))
            value = *in;
    };
    read(port_tempo, c.tempo);
    read(port_beats_per_bar, c.beats_per_bar);
    read(port_lead, c.lead);
    read(port_anticipate, c.anticipate);
    read(port_key, c.key);
    read(port_model, c.model);
    read(port_octave, c.octave);
    read(port_velocity, c.velocity);
    read(port_channel, c.channel);
    read(port_strokes, c.strokes);
    read(port_phrase_end_bars, c.phrase_end_bars);
    read(port_tolerance, c.tolerance);
    read(port_release_gap, c.release_gap);
    read(port_listen, c.listen);
    read(port_downbeat_window, c.downbeat_window);
    read(port_pickup, c.pickup);
    return c;
}

void Accompanist::apply_settings() noexcept {
    accompany::Settings wanted = to_settings(read_controls());
    wanted.model = restored_model_.apply(wanted.model);
    wanted.key = restored_key_.apply(wanted.key);
    if (wanted == applied_)
        return;
    engine_.set_settings(wanted);
    applied_ = engine_.settings();
    saved_model_.store(static_cast<int>(applied_.model), std::memory_order_relaxed);
    saved_key_.store(accompany::key_code(applied_.key), std::memory_order_relaxed);
}

void Accompanist::activate() noexcept {
    apply_settings();
}

void Accompanist::deactivate() noexcept {
    engine_.panic();
}

void Accompanist::follow_reset() noexcept {
    const auto* level = static_cast<const float*>(ports_[port_reset]);
    const bool high = level != nullptr && *level > 0.5f;
    if (high && !reset_high_)
        engine_.panic();
    reset_high_ = high;
}

void Accompanist::run(std::uint32_t frames) noexcept {
    apply_settings();
    follow_reset();
    const ReadResult input =
        read_notes(static_cast<const LV2_Atom_Sequence*>(ports_[port_melody_in]), atom_sequence_,
                   midi_event_, frames, input_);
    input_dropped_ += input.dropped;
    const std::int64_t period_start = engine_.now();
    engine_.process(frames, std::span<const midi::MidiEvent>(input_.data(), input.count));
    chords_out_.write(static_cast<LV2_Atom_Sequence*>(ports_[port_chords_out]), engine_.chords());
    // Each chord on cue_out carries its lead, so the robot strikes when this engine meant.
    const std::size_t cues =
        midi::cue_lead::stamp(engine_.cues(), applied_.lead, stamped_cues_, cues_dropped_);
    cue_out_.write(static_cast<LV2_Atom_Sequence*>(ports_[port_cue_out]),
                   std::span<const midi::MidiEvent>(stamped_cues_.data(), cues));
    // Each decision goes out on notify, its bar line timed from this cycle's first frame.
    reports_out_.begin(static_cast<LV2_Atom_Sequence*>(ports_[port_notify]));
    while (const auto report = engine_.reports().try_pop())
        if (!reports_out_.write(*report, report->bar_line - period_start))
            ++reports_dropped_;
    reports_out_.end();
    write_outputs();
}

void Accompanist::set_output(PortIndex port, float value) noexcept {
    if (auto* out = static_cast<float*>(ports_[port]))
        *out = value;
}

void Accompanist::write_outputs() noexcept {
    const ControlOutputs out = to_outputs(engine_.status());
    set_output(port_bar, out.bar);
    set_output(port_tracked_tempo, out.tracked_tempo);
    set_output(port_chord, out.chord);
    set_output(port_next_chord, out.next_chord);
    set_output(port_ck, out.ck);
    set_output(port_lstm_loaded, out.lstm_loaded);
}

LV2_State_Status Accompanist::save(LV2_State_Store_Function store,
                                   LV2_State_Handle handle) const noexcept {
    SavedSettings settings;
    settings.model =
        static_cast<accompany::ModelChoice>(saved_model_.load(std::memory_order_relaxed));
    settings.key = accompany::key_from_code(saved_key_.load(std::memory_order_relaxed));
    return save_settings(state_urids_, settings, store, handle);
}

LV2_State_Status Accompanist::restore(LV2_State_Retrieve_Function retrieve,
                                      LV2_State_Handle handle) noexcept {
    const RestoredSettings restored = restore_settings(state_urids_, retrieve, handle);
    if (restored.model) {
        restored_model_.hold(*restored.model);
        saved_model_.store(static_cast<int>(*restored.model), std::memory_order_relaxed);
    }
    if (restored.has_key) {
        restored_key_.hold(restored.key);
        saved_key_.store(accompany::key_code(restored.key), std::memory_order_relaxed);
    }
    return LV2_STATE_SUCCESS;
}

} // namespace duet::plugins::accompanist
