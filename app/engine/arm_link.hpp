#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace duet::jack {
class Client;
}
namespace duet::host {
class Instance;
}

namespace duet::engine {

class Rehearsal;

/// What the human hears as their partner, and so what the synth sounds and the meter measures.
enum class PartnerSource {
    chords,   ///< no arm is active: the accompanist's chords_out, through the synth
    arm_keys, ///< the arm in simulation or emulator: the keys it strikes (keys_out), through the
              ///< synth
    piano,    ///< the arm on a real piano: the piano's own MIDI out (the session names it)
    none,     ///< a real arm, but no piano output named: nothing to measure
};

std::string_view name(PartnerSource source) noexcept;

/// The arm's side of the patch, as ArmLink last derived it.
struct ArmLinkState {
    bool arm_active = false;  ///< a robot plugin, not bypassed, fed by the accompanist's cues
    std::string mode;         ///< its mode when active ("simulation", "emulator", "robot")
    double required_lead = 0; ///< s, the arm's `lead` output (0 until it has measured a stroke)
    double lead = 0;          ///< s, what the accompanist is told: required_lead to the ms, or 0
    PartnerSource partner = PartnerSource::chords;
    std::string partner_port; ///< the port heard and measured ("client:port"); empty for none
    std::string synth_port;   ///< what the synth sounds: partner_port, or none for a real piano
    float late_cues = 0;      ///< cues the arm got with less than the lead it needs
    float late_keys = 0;      ///< keys the simulated arm computed too late for their period
    float retimes = 0;        ///< strokes the arm moved to a retimed time
    float late_retimes = 0;   ///< retimes too late to move their stroke

    friend bool operator==(const ArmLinkState&, const ArmLinkState&) = default;
};

/// What the arm's side of a patch is derived from, whichever backend runs it (JACK, offline).
struct ArmView {
    const host::Instance* accompanist = nullptr; ///< the session's first accompanist, or null
    std::string accompanist_client;              ///< its client's name
    const host::Instance* arm = nullptr;         ///< the session's first robot, or null
    std::string arm_client;
    bool cues_reach_arm = false; ///< the accompanist's cue_out feeds the arm's cue_in
    std::string piano_port;      ///< the session's robot.piano_port
};

/// The state the patch must be in for `view` (ArmLink's rules).
ArmLinkState derive_arm_link(const ArmView& view);

/// Keeps a rehearsal's patch true to its arm: one lead for the whole patch, set once, and one
/// partner heard and measured, never doubled (DESIGN: the lead; what the human hears).
///
/// - **The lead.** While the arm is active, the accompanist anticipates by the arm's required
///   lead (its `lead` output, rounded up to a millisecond), following it live when the servo
///   settings, the controller's rate or the mode change it; otherwise lead 0 at the bar line.
///   The accompanist stamps each cue with that lead (midi::cue_lead) and the robot strikes by the
///   stamp, so the two can never disagree, in this host or any other. A lead still too short (the
///   moment the arm asks for more) is counted by the robot (late_cues) and shown, as are the
///   keys its simulation computed too late for their audio period (late_keys: a loaded machine).
/// - **The partner.** With no active arm the synth sounds chords_out and the meter measures it.
///   With the arm in simulation or emulator mode the synth sounds the arm's keys_out instead and
///   the meter measures those: chords_out goes to neither. In robot mode the real piano sounds:
///   the synth sounds nothing of Duet's, and the meter measures the piano's MIDI out (the
///   session's robot.piano_port; none when it is not named).
///   Only the connections from those sources (chords_out, keys_out, the piano port) into the
///   synth's midi_in and the meter's partner_in are managed; every other connection is the
///   musician's.
///
/// Polled by the rehearsal's thread (Rehearsal::poll()); cheap when nothing changed.
class ArmLink {
public:
    explicit ArmLink(Rehearsal& rehearsal) : rehearsal_(rehearsal) {}

    /// Derives the state from the plugins and the graph and applies it. Returns true when the
    /// state differs from the last update's.
    bool update();
    const ArmLinkState& state() const { return state_; }
    /// One line for the user: "measuring Duet Robot:keys_out (the arm's keys, simulation);
    /// lead 0.964 s".
    std::string describe() const;

private:
    ArmLinkState derive() const;
    void apply(const ArmLinkState& wanted);
    /// Makes `wanted` (empty: none) the only one of `managed` feeding `destination`.
    void feed(const std::string& destination, const std::string& wanted,
              const std::vector<std::string>& managed);

    Rehearsal& rehearsal_;
    ArmLinkState state_;
    bool applied_once_ = false;
};

} // namespace duet::engine
