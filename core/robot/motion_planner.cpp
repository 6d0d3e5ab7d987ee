#include "robot/motion_planner.hpp"

#include <algorithm>
#include <cmath>

namespace duet::robot {

MotionPlanner::MotionPlanner(const Keyboard& keyboard, const StrokeProfile& profile,
                             const StrokeSettings& stroke, const PlannerTiming& timing,
                             music::Chord start)
    : keyboard_(&keyboard), profile_(&profile), stroke_(stroke), timing_(timing) {
    settled_x_ = keyboard.white_key_x(keyboard.root_offset(start));
    // The fingertips leave the keys when the rising stroke passes the key tops again.
    const double travel = stroke.hover + stroke.press;
    const double top = stroke.hover / travel;
    release_ = profile.duration();
    for (double t = profile.bottom_time(); t <= profile.duration(); t += 0.0001)
        if (profile.depth(t) < top) {
            release_ = t;
            break;
        }
}

double MotionPlanner::required_lead() const noexcept {
    const ChordRoots& roots = keyboard_->calibration().chord_roots;
    const auto [lo, hi] = std::minmax_element(roots.begin(), roots.end());
    return timing_.stroke_lead +
           shortest_switch((*hi - *lo) * keyboard_->geometry().white_key_width, timing_.switching);
}

bool MotionPlanner::cue(const Cue& cue, double now) noexcept {
    if (!std::isfinite(cue.sound_time) || !std::isfinite(now) || count_ == kCapacity)
        return false;
    const PlannedStroke s = plan(cue, now, nullptr);
    queue_[(head_ + count_) % kCapacity] = s;
    ++count_;
    last_ = s;
    any_ = true;
    return true;
}

RetimeResult MotionPlanner::retime(double intended, double sound_time,
                                   double frozen_until) noexcept {
    if (!std::isfinite(intended) || !std::isfinite(sound_time) || !std::isfinite(frozen_until))
        return RetimeResult::unknown;
    // The stroke due nearest that time, within kRetimeMatch.
    std::size_t first = count_;
    double nearest = kRetimeMatch;
    for (std::size_t i = 0; i < count_; ++i) {
        const double off = std::abs(stroke(i).intended - intended);
        if (off <= nearest) {
            nearest = off;
            first = i;
        }
    }
    if (first == count_)
        return RetimeResult::unknown;
    if (stroke(first).start < frozen_until)
        return RetimeResult::too_late;
    // From the stroke before it (or the last one done, or none), plan it and those after again.
    if (first > 0) {
        last_ = stroke(first - 1);
        any_ = true;
    } else {
        last_ = forgotten_;
        any_ = any_forgotten_;
    }
    RetimeResult result = RetimeResult::moved;
    for (std::size_t i = first; i < count_; ++i) {
        const PlannedStroke old = stroke(i);
        const bool moving = old.move.keys != 0 && old.move_start < frozen_until;
        Cue cue{old.chord, i == first ? sound_time : old.intended};
        PlannedStroke fresh =
            plan(cue, std::max(old.arrival, frozen_until), moving ? &old : nullptr);
        fresh.arrival = old.arrival;
        if (i == first && fresh.late)
            result = RetimeResult::moved_partly;
        slot(i) = fresh;
        last_ = fresh;
        any_ = true;
    }
    return result;
}

double MotionPlanner::early_arrival(double window, double needed) const noexcept {
    // The hand arrives up to arrive_early before the stroke, so a retime can bring it forward.
    return std::clamp(window - needed, 0.0, timing_.arrive_early);
}

ChordSwitch MotionPlanner::direct_move(int keys, double d, double window,
                                       double needed) const noexcept {
    ChordSwitch move;
    move.keys = keys;
    move.distance = keys * d;
    move.duration = std::max(window - early_arrival(window, needed), needed);
    move.late = window < needed;
    return move;
}

PlannedStroke MotionPlanner::plan(const Cue& cue, double now,
                                  const PlannedStroke* kept) const noexcept {
    const double d = keyboard_->geometry().white_key_width;
    const double duration = profile_->duration();
    PlannedStroke s;
    s.chord = cue.chord;
    s.intended = cue.sound_time;
    s.x = keyboard_->white_key_x(keyboard_->root_offset(cue.chord));
    const double ideal = cue.sound_time - timing_.stroke_lead;
    double start = std::max(ideal, now);
    if (any_)
        start = std::max(start, last_.end); // never overlap the stroke before
    const double from = any_ ? last_.x : settled_x_;
    const int keys = static_cast<int>(std::lround((s.x - from) / d));
    if (kept != nullptr) {
        // A move under way keeps its course: the stroke waits for its end.
        s.move = kept->move;
        s.move_start = kept->move_start;
        start = std::max(start, s.move_start + s.move.duration);
    } else if (keys != 0) {
        const double needed = shortest_switch(keys * d, timing_.switching);
        ChordSwitch move;
        double move_start = now;
        if (any_ && last_.end > now) {
            // The last stroke is still to come or under way: the move may borrow from it.
            // Filling the gap after it, the move ends up to arrive_early before the stroke.
            const double early = early_arrival(start - last_.start - duration, needed);
            move = plan_switch(keys, d, duration, release_, start - last_.start - early,
                               timing_.switching);
            move_start = last_.start + move.start;
            if (move_start < now) { // too early: the cue came after that moment
                move_start = now;
                move = direct_move(keys, d, start - now, needed);
            }
        } else {
            if (any_)
                move_start = std::max(now, last_.end);
            move = direct_move(keys, d, start - move_start, needed);
        }
        move.start = 0.0; // offsets are taken from move_start
        start = std::max(start, move_start + move.duration);
        s.move = move;
        s.move_start = move_start;
    } else {
        s.move.start = 0.0;
        s.move_start = start;
    }
    s.start = start;
    s.end = start + duration;
    s.delay = std::max(0.0, start - ideal);
    s.late = s.delay > 1e-9;
    s.arrival = now;
    return s;
}

double MotionPlanner::along(double t) const noexcept {
    double x = settled_x_;
    for (std::size_t i = 0; i < count_; ++i) {
        const PlannedStroke& s = stroke(i);
        if (s.move.keys == 0)
            continue;
        if (t < s.move_start)
            break;
        x = s.x - s.move.distance + s.move.offset(t - s.move_start);
    }
    return x;
}

double MotionPlanner::lift(double t) const noexcept {
    for (std::size_t i = 0; i < count_; ++i) {
        const PlannedStroke& s = stroke(i);
        if (t < s.start)
            break;
        if (t < s.end)
            return stroke_.hover - (stroke_.hover + stroke_.press) * profile_->depth(t - s.start);
    }
    return stroke_.hover;
}

Pose MotionPlanner::reference(double t) const noexcept {
    Pose pose = keyboard_->reference_hand();
    pose.translation() += keyboard_->frame().linear() * Eigen::Vector3d(along(t), 0.0, lift(t));
    return pose;
}

void MotionPlanner::forget_before(double t) noexcept {
    while (count_ > 0 && queue_[head_].end < t) {
        settled_x_ = queue_[head_].x;
        forgotten_ = queue_[head_];
        any_forgotten_ = true;
        head_ = (head_ + 1) % kCapacity;
        --count_;
    }
}

} // namespace duet::robot
