#pragma once

#include "arm/arm_driver.hpp"
#include "common/host_clock.hpp"
#include "common/midi_output.hpp"
#include "cue_chords.hpp"
#include "midi/cue_lead.hpp"
#include "midi/midi_event.hpp"
#include "ports.hpp"
#include "robot/keyboard_geometry.hpp"
#include "state.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>

#include <lv2/atom/atom.h>
#include <lv2/log/logger.h>
#include <lv2/state/state.h>
#include <lv2/urid/urid.h>

namespace duet::plugins::robot {

/// One instance of the Duet Robot: the accompanist's cues (`cue_in`) become strokes of the arm,
/// driven by an arm::ArmDriver on its own control thread — the built-in simulation, Duet's
/// emulator in process, or a UR controller over RTDE — and the notes the simulated or emulated
/// hand strikes come back on `keys_out`.
///
/// Clocks: in simulation the driver's time is the host's, the frames run divided by the rate;
/// each run() posts the end of its period to the driver, which runs the arm's control cycles up
/// to it on its own thread (post_advance, without waiting; free-wheeling, advance_to, waiting),
/// so that live and offline the cycles fall alike. A key that thread computed too late for its
/// period goes out in the next, at the period's first frame, and is counted (late_keys). A real
/// or emulated controller keeps real time: the driver's steady clock.
///
/// Times: a cue at frame f of a period that run() began at driver time t sounds at
/// t + f / rate + the cue's lead: the one the cue stream carries (the accompanist stamps each
/// chord with its lead, midi::cue_lead), or the cue_lead control for a stream without one; a key
/// the hand struck at driver time k goes out at the frame (k − t + period) · rate of the next
/// period, clamped into it (one period late, spacing kept). In simulation and emulator modes
/// keys_out is what sounds, so the hand strikes a period early (the lead output includes that
/// period): the keys sound when the cue said. A retime on the cue stream (midi::cue_lead::Retime)
/// moves the stroke it names, reckoned the same way, as far as the planner can
/// (robot::MotionPlanner::retime).
///
/// Threads: the constructor loads the arm, measures its strokes and starts the control thread;
/// run() only reads and writes lock-free rings and atomics, never allocating, locking or
/// blocking. save() may run beside run(); restore() never does (a restored keyboard calibration
/// replaces the driver there).
class RobotOutput {
public:
    /// Throws std::runtime_error when the arm's description cannot be read from the bundle.
    RobotOutput(double sample_rate, const std::filesystem::path& bundle, const LV2_URID_Map& map,
                LV2_Log_Log* log);
    /// Stops the arm (a controller gets stopj) and the control thread.
    ~RobotOutput();
    RobotOutput(const RobotOutput&) = delete;
    RobotOutput& operator=(const RobotOutput&) = delete;

    void connect(std::uint32_t port, void* data) noexcept;
    void activate() noexcept;
    void run(std::uint32_t frames) noexcept;

    LV2_State_Status save(LV2_State_Store_Function store, LV2_State_Handle handle) const noexcept;
    LV2_State_Status restore(LV2_State_Retrieve_Function retrieve,
                             LV2_State_Handle handle) noexcept;

private:
    float control(PortIndex port, float fallback) const noexcept;
    void apply_controls() noexcept;
    void read_cues(std::uint32_t frames, double period_start) noexcept;
    void cue(const CueGroup& group, double period_start, double lead) noexcept;
    /// A retime on the cue stream at `frame`: the stroke it names gets its new time.
    void retime(const midi::cue_lead::Retime& retime, std::uint32_t frame,
                double period_start) noexcept;
    /// The driver's time of frame `frame` of the period that began at `period_start`.
    double arrival_at(std::uint32_t frame, double period_start) const noexcept;
    /// When the hand strikes for a sound `after` s past `arrival` (a key period early where
    /// keys_out is what sounds).
    double strike_at(double arrival, double after) const noexcept;
    /// The lead of the cues arriving now: the one the cue stream carries (midi::cue_lead), or
    /// the cue_lead control for a stream that carries none.
    double cue_lead() const noexcept;
    void patch(const LV2_Atom_Object& object) noexcept;
    void write_keys(std::uint32_t frames, double period_start) noexcept;
    void write_outputs() noexcept;
    void set_output(PortIndex port, float value) noexcept;
    /// Hooks the driver's log and starts it.
    void start_driver();
    /// Restarts the arm with `calibration`: a new driver replaces the running one, gets the
    /// address, and every control is sent to it again at the next run().
    void recalibrate(const duet::robot::KeyboardCalibration& calibration);

    const double sample_rate_;
    const std::filesystem::path urdf_;
    LV2_Log_Logger logger_;
    const LV2_URID atom_sequence_, atom_object_, atom_string_, atom_int_, atom_urid_, midi_event_;
    const LV2_URID patch_set_, patch_property_, patch_value_;
    const AddressUrids address_urids_;
    const LV2_URID keyboard_; ///< the keyboard property
    std::array<void*, port_count> ports_{};

    duet::robot::KeyboardCalibration calibration_; ///< the driver's; changed by restore() only
    std::unique_ptr<arm::ArmDriver> driver_;
    CueChords chords_;
    midi::cue_lead::Reader stream_lead_;
    double group_lead_ = 0.0; ///< the lead of the group in progress
    std::array<midi::MidiEvent, 128> cue_notes_{};
    std::array<midi::MidiEvent, 256> keys_{};
    /// Keys struck after the period they were popped in began, waiting for the next period.
    std::array<duet::robot::KeyEvent, 32> held_keys_{};
    std::size_t held_count_ = 0;
    bool free_wheeling_ = false; ///< the host runs faster than real time (lv2:freeWheeling)
    /// Whose clock the periods are timed on: the driver's steady clock (a real or emulated
    /// controller keeps real time), or the host's, the frames run (the simulation, stepped by
    /// each period without waiting, or free-wheeling, waiting for it).
    enum class Clock { unset, steady, host, free_wheeling };
    Clock clock_ = Clock::unset;
    double clock_origin_ = 0.0;    ///< driver time of the host's clock's frame 0
    std::uint64_t frames_run_ = 0; ///< frames run since clock_origin_, and frames skipped
    /// The host's own clock, from the time:Position it writes on cue_in: cycles it skipped (an
    /// xrun) move the count on, so that the arm keeps the clock the other clients' notes are in.
    HostClock host_clock_;
    MidiOutput keys_out_;

    float mode_ = -1.0f, rate_ = 0.0f, estop_ = -1.0f, auto_reconnect_ = -1.0f;
    float lookahead_ = -1.0f, gain_ = -1.0f;
    bool reset_was_high_ = false;
    arm::AddressRequest pending_address_; ///< edited by patch:Set, sent when complete
    alignas(8) std::array<std::uint8_t, 1024> patch_buffer_{}; ///< an aligned copy of an object
    double last_period_start_ = -1.0;
    std::uint64_t unplayable_ = 0; ///< cue groups that were no triad of C
    std::uint64_t late_ = 0;       ///< cues that came with less than the required lead
    /// s from a simulated or emulated hand's strike to its key on keys_out (one period); 0 in
    /// robot mode, where the piano sounds the strike itself. Part of the lead output.
    double key_latency_ = 0.0;
};

} // namespace duet::plugins::robot
