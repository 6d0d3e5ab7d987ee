#pragma once

#include "accompany/engine.hpp"
#include "bar_reports.hpp"
#include "common/midi_output.hpp"
#include "controls.hpp"
#include "midi/midi_event.hpp"
#include "model/lstm_chord_model.hpp"
#include "ports.hpp"
#include "restored_setting.hpp"
#include "state.hpp"

#include <array>
#include <atomic>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>

#include <lv2/log/log.h>
#include <lv2/state/state.h>
#include <lv2/urid/urid.h>

namespace duet::plugins::accompanist {

/// One instance of the Duet Accompanist: an accompany::Engine fed from `melody_in`, its chord
/// and cue events written to `chords_out` and `cue_out` at their frames, its settings read from
/// the control ports every cycle and its status written to the output controls.
///
/// Threads: the constructor loads the model and allocates everything; connect(), activate(),
/// run() and deactivate() do not allocate, lock, do I/O or throw. save() may run beside run()
/// (it reads only atomics); restore() never does (LV2's instantiation class).
class Accompanist {
public:
    /// Loads the LSTM from `bundle`/model_file; when that fails, logs why through `log` (stderr
    /// when the host offers no log) and plays the template baseline. Throws std::bad_alloc, or
    /// std::invalid_argument for a sample rate that is not positive.
    Accompanist(double sample_rate, const std::filesystem::path& bundle, const LV2_URID_Map& map,
                LV2_Log_Log* log);

    Accompanist(const Accompanist&) = delete;
    Accompanist& operator=(const Accompanist&) = delete;

    void connect(std::uint32_t port, void* data) noexcept;
    void activate() noexcept;
    void run(std::uint32_t frames) noexcept;
    /// Ends the phrase: the next cycle (after the next activate) first releases every chord and
    /// cue note still sounding, at frame 0.
    void deactivate() noexcept;

    LV2_State_Status save(LV2_State_Store_Function store, LV2_State_Handle handle) const noexcept;
    LV2_State_Status restore(LV2_State_Retrieve_Function retrieve,
                             LV2_State_Handle handle) noexcept;

    bool lstm_loaded() const noexcept { return lstm_ != nullptr; }

private:
    ControlInputs read_controls() const noexcept;
    void apply_settings() noexcept;
    void write_outputs() noexcept;
    void set_output(PortIndex port, float value) noexcept;
    /// Ends the phrase on a rise of the reset trigger.
    void follow_reset() noexcept;

    const LV2_URID atom_sequence_;
    const LV2_URID midi_event_;
    const StateUrids state_urids_;
    std::array<void*, port_count> ports_{};

    std::unique_ptr<model::LstmChordModel> lstm_; ///< null when the model did not load
    accompany::Engine engine_;
    accompany::Settings applied_; ///< what the engine was last given

    RestoredSetting<accompany::ModelChoice> restored_model_;
    RestoredSetting<std::optional<music::Key>> restored_key_;
    /// The model choice and key code in effect, for save() on another thread.
    std::atomic<int> saved_model_;
    std::atomic<int> saved_key_;

    std::array<midi::MidiEvent, accompany::Engine::max_events_per_period> input_{};
    std::uint64_t input_dropped_ = 0;
    bool reset_high_ = false; ///< the reset trigger's level in the last period
    MidiOutput chords_out_;
    MidiOutput cue_out_;
    BarReportWriter reports_out_;
    std::uint64_t reports_dropped_ = 0; ///< reports notify had no room for
    /// The engine's cues with their lead (midi::cue_lead): two controllers before each chord,
    /// and every event of a period could begin one.
    std::array<midi::MidiEvent, 3 * accompany::Engine::max_events_per_period> stamped_cues_{};
    std::size_t cues_dropped_ = 0;
};

} // namespace duet::plugins::accompanist
