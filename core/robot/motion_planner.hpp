#pragma once

#include "music/chord.hpp"
#include "robot/chord_switch.hpp"
#include "robot/joints.hpp"
#include "robot/keyboard.hpp"
#include "robot/stroke.hpp"

#include <array>
#include <cstddef>

namespace duet::robot {

/// What the accompanist asks for: `chord` must sound at `sound_time` (s, on the planner's clock).
/// A cue arrives `lead` before that (a MIDI chord on the cue output).
struct Cue {
    music::Chord chord = music::Chord::C;
    double sound_time = 0.0;
};

/// The planner's timing: how long before its sound a stroke must start (the stroke's own lead,
/// servo and MPC lag included), and how fast the hand may travel along the keyboard.
struct PlannerTiming {
    double stroke_lead = 0.255; ///< s from a stroke's commanded start to its note sounding
    SwitchLimits switching;
    /// s: a move that has the time ends this long before its stroke, the hand hovering over the
    /// new chord, so that a retime can bring the stroke that much earlier.
    double arrive_early = 0.1;
};

/// One planned keystroke: where, when it starts, and when it should sound.
struct PlannedStroke {
    music::Chord chord = music::Chord::C;
    double intended = 0.0;   ///< s, when the cue asked it to sound
    double start = 0.0;      ///< s, the commanded stroke's start
    double end = 0.0;        ///< s, start + the stroke's duration
    double x = 0.0;          ///< m, the chord's root along the keyboard (keyboard frame x)
    bool late = false;       ///< it starts later than intended + stroke_lead allows (sounds late)
    double delay = 0.0;      ///< s it is late by (0 when on time)
    ChordSwitch move;        ///< the move into this chord (keys = 0 when the hand was there)
    double move_start = 0.0; ///< s, absolute start of that move
    double arrival = 0.0;    ///< s, when its cue arrived (no move starts before)
};

/// What a retime did to the stroke it named.
enum class RetimeResult {
    moved,        ///< the stroke starts when the new time asks
    moved_partly, ///< towards it, as far as the move into its chord or the stroke before allow
    too_late,     ///< the stroke is already under way or within the preview: it keeps its time
    unknown,      ///< no planned stroke was due at that time
};

/// Turns the accompanist's cue stream into the hand's Cartesian reference: strokes (the Matsuoka
/// profile, straight down along the keyboard's z) and, between chords, minimum-jerk moves along
/// the keyboard's x (ChordSwitch, borrowing ζ of the last stroke when the gap is short). Each cue
/// is planned when it arrives, after those already planned: the stroke starts stroke_lead before
/// the cue's sound time; a chord change moves the hand in the window between the last stroke's
/// release (or the cue's arrival, whichever is later) and that start, ending up to arrive_early
/// before it where the window is long enough (a retime can then bring the stroke forward; see
/// retime()). When the window is too short
/// the move takes its shortest time and the stroke waits for it (late); a stroke that would
/// overlap the one before waits for it as well.
///
/// Real-time safe: a fixed-size queue, no allocation after construction, every call noexcept.
class MotionPlanner {
public:
    static constexpr std::size_t kCapacity = 64; ///< strokes planned and not yet finished

    /// `keyboard` and `profile` must outlive the planner. The hand starts hovering over `start`.
    MotionPlanner(const Keyboard& keyboard, const StrokeProfile& profile,
                  const StrokeSettings& stroke, const PlannerTiming& timing,
                  music::Chord start = music::Chord::C);

    /// Plans the cue's stroke, `now` being the time it arrived. False when the queue is full
    /// or the cue's time is not finite (the cue is dropped).
    bool cue(const Cue& cue, double now) noexcept;

    /// A new sound time for the stroke that was to sound at `intended` (the nearest within
    /// kRetimeMatch): it is planned again from there, and the strokes after it with it, as if
    /// their cues had come with those times. Nothing before `frozen_until` changes (the reference
    /// the controller has already looked at): a stroke starting before it keeps its time, a move
    /// under way its course, and the stroke then starts no earlier than that move ends.
    RetimeResult retime(double intended, double sound_time, double frozen_until) noexcept;
    /// s: a retime names the stroke due nearest its time, within this (the two times are reckoned
    /// in different periods: a steady clock's wake-up and a period's length may move them apart;
    /// strokes are a sixteenth, 75 ms or more, apart).
    static constexpr double kRetimeMatch = 0.02;

    /// The hand's reference pose at time t (base frame). Times at or after the last call to
    /// forget_before() only.
    Pose reference(double t) const noexcept;
    /// The reference's parts: x along the keyboard (m, keyboard frame, the little finger's key
    /// centre) and the fingertips' height above the key tops (m).
    double along(double t) const noexcept;
    double lift(double t) const noexcept;

    /// Drops strokes and moves finished before t (call once a cycle).
    void forget_before(double t) noexcept;

    /// The strokes planned so far and not forgotten, in time order.
    std::size_t planned() const noexcept { return count_; }
    const PlannedStroke& stroke(std::size_t i) const noexcept {
        return queue_[(head_ + i) % kCapacity];
    }
    /// The last stroke planned (valid once a cue was accepted), kept after it is forgotten.
    const PlannedStroke& last_planned() const noexcept { return last_; }
    bool any_planned() const noexcept { return any_; }

    const PlannerTiming& timing() const noexcept { return timing_; }
    const StrokeSettings& stroke_settings() const noexcept { return stroke_; }
    /// The lead the accompanist must give its cues so that no stroke is late: stroke_lead plus
    /// the longest chord switch of this keyboard's placement at its shortest.
    double required_lead() const noexcept;

private:
    /// Plans `cue` after last_ (the stroke before it, when any_), no move starting before
    /// `now`; `kept` is a move already under way to keep.
    PlannedStroke plan(const Cue& cue, double now, const PlannedStroke* kept) const noexcept;
    /// How long before its stroke a move with `window` s that needs `needed` ends: up to
    /// arrive_early of what the window has to spare.
    double early_arrival(double window, double needed) const noexcept;
    /// A move of `keys` white keys of width `d` that fills `window` s (at least `needed`, its
    /// shortest), ending early_arrival() before it; late when the window is shorter.
    ChordSwitch direct_move(int keys, double d, double window, double needed) const noexcept;
    PlannedStroke& slot(std::size_t i) noexcept { return queue_[(head_ + i) % kCapacity]; }

    const Keyboard* keyboard_;
    const StrokeProfile* profile_;
    StrokeSettings stroke_;
    PlannerTiming timing_;
    double release_ = 0.0; ///< s from a stroke's start to the fingertips leaving the keys
    double settled_x_ = 0.0;
    std::array<PlannedStroke, kCapacity> queue_{};
    std::size_t head_ = 0;
    std::size_t count_ = 0;
    PlannedStroke last_{};
    bool any_ = false;
    PlannedStroke forgotten_{}; ///< the last stroke forget_before() dropped
    bool any_forgotten_ = false;
};

} // namespace duet::robot
