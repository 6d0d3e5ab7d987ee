#include "accompany/engine.hpp"

#include "music/chord.hpp"
#include "music/keystrokes.hpp"
#include "music/tokenizer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace duet::accompany {

namespace {

constexpr std::size_t kReportCapacity = 256;
constexpr double kNever = std::numeric_limits<double>::infinity();
/// An automatic pickup is looked for once the onsets reach the last beat of bar 2 (less this),
/// and taken when a bar-line placement's evidence is this many times that of none, plus half a
/// beat.
constexpr double kPickupSlack = 0.25;
constexpr double kPickupEvidenceRatio = 1.5;
/// A held note keeps a phrase alive, but not for ever (a stuck key): this many phrase lengths
/// after the last onset the phrase ends anyway.
constexpr double kStuckNoteFactor = 8.0;

bool is_rest_bar(const music::BarTokens& tokens) noexcept {
    return std::all_of(tokens.begin(), tokens.end(),
                       [](music::Token t) { return t == music::kRest; });
}

/// Root-position triad with the root in `octave`, moved from C into `key`, each key in 0..127.
std::array<std::uint8_t, 3> voiced(music::Chord chord, int octave, const music::Key& key) noexcept {
    static constexpr std::array<std::array<int, 3>, music::kChordCount> kPitchClasses = {
        {{0, 4, 7}, {2, 5, 9}, {4, 7, 11}, {5, 9, 0}, {7, 11, 2}, {9, 0, 4}, {11, 2, 5}}};
    const auto& pcs = kPitchClasses[static_cast<std::size_t>(music::index(chord))];
    const int root = 12 * (octave + 1) + pcs[0] - key.shift_to_c();
    std::array<std::uint8_t, 3> keys{};
    for (std::size_t i = 0; i < 3; ++i) {
        const int pitch = root + (pcs[i] - pcs[0] + 12) % 12;
        keys[i] = static_cast<std::uint8_t>(std::clamp(pitch, 0, 127));
    }
    return keys;
}

} // namespace

Engine::Engine(double sample_rate, const Settings& settings, model::ChordModel* lstm)
    : sample_rate_(sample_rate), settings_(sanitized(settings)), lstm_(lstm),
      reports_(kReportCapacity) {
    if (!(sample_rate > 0.0) || !std::isfinite(sample_rate))
        throw std::invalid_argument("accompany::Engine: the sample rate must be positive");
    phrase_bpb_ = settings_.beats_per_bar;
}

std::span<const midi::MidiEvent> Engine::chords() const noexcept {
    return {chord_out_.data(), chord_count_};
}

std::span<const midi::MidiEvent> Engine::cues() const noexcept {
    return {cue_out_.data(), cue_count_};
}

void Engine::set_settings(const Settings& settings) noexcept {
    settings_ = sanitized(settings);
}

void Engine::panic() noexcept {
    panic_ = true;
}

std::int64_t Engine::frame_at(double time) const noexcept {
    const double f = std::round(time * sample_rate_);
    constexpr double limit = 9.0e18;
    return static_cast<std::int64_t>(std::clamp(f, -limit, limit));
}

model::ChordModel& Engine::active_model() noexcept {
    if (settings_.model == ModelChoice::lstm && lstm_ != nullptr)
        return *lstm_;
    return template_;
}

const model::ChordModel& Engine::active_model() const noexcept {
    return const_cast<Engine*>(this)->active_model();
}

Status Engine::status() const noexcept {
    Status s;
    s.lstm_available = lstm_ != nullptr;
    s.key = key_;
    if (!running_) {
        s.bpm = settings_.tempo_bpm;
        return s;
    }
    s.bar = bar_;
    s.bpm = tracker_.bpm();
    s.chord = current_chord_;
    s.strokes = current_chord_ ? current_strokes_ : 0;
    if (decided_) {
        if (next_.played)
            s.next_chord = next_.chord;
    } else {
        const model::ChordModel& m = active_model();
        if (m.steps() > 0)
            s.next_chord = m.chord();
    }
    return s;
}

bool Engine::idle() const noexcept {
    return !running_ && !panic_ && chord_stream_.pending() == 0 && cue_stream_.pending() == 0;
}

void Engine::process(std::uint32_t frames, std::span<const midi::MidiEvent> input) noexcept {
    const std::int64_t start = now_;
    const std::int64_t end = now_ + frames;
    if (panic_) {
        end_phrase(start);
        panic_ = false;
    }
    std::int64_t last = start;
    cursor_ = start;
    for (const midi::MidiEvent& event : input) {
        const std::int64_t frame = std::max(
            last, start + std::min<std::int64_t>(event.frame, frames > 0 ? frames - 1 : 0));
        last = frame;
        advance_to(frame);
        cursor_ = frame;
        handle(event, frame);
    }
    advance_to(end);
    chord_count_ = chord_stream_.emit(start, end, chord_out_);
    cue_count_ = cue_stream_.emit(start, end, cue_out_);
    merge_retimes(start);
    now_ = end;
}

void Engine::retime_cued(std::int64_t frame) noexcept {
    const double now = seconds(frame);
    std::size_t kept = 0;
    for (std::size_t i = 0; i < cued_count_; ++i)
        if (cued_[i].promised > now) // else it sounds (or sounded) already
            cued_[kept++] = cued_[i];
    cued_count_ = kept;
    // Strokes moving later go newest first, those moving earlier oldest first, so that no stroke
    // is moved onto the time by which a later retime of this onset names another.
    const auto retime = [&](CuedStroke& c, bool later) {
        const double target = std::max(tracker_.time_of(c.beats), now);
        if (!(std::abs(target - c.promised) >= kRetimeStep) || (target > c.promised) != later)
            return;
        if (pending_retime_count_ == pending_retimes_.size()) {
            ++retimes_dropped_;
            return;
        }
        pending_retimes_[pending_retime_count_++] = {
            frame, c.channel, {c.promised - now, target - now}, c.beats, c.promised};
        // What the reader will take it for: whole milliseconds from here.
        c.promised = now + std::round((target - now) * 1000.0) / 1000.0;
    };
    for (std::size_t i = cued_count_; i > 0; --i)
        retime(cued_[i - 1], true);
    for (std::size_t i = 0; i < cued_count_; ++i)
        retime(cued_[i], false);
}

void Engine::merge_retimes(std::int64_t start) noexcept {
    if (pending_retime_count_ == 0)
        return;
    // Each retime after the period's cue events at its frame (the stroke it names was cued
    // before it).
    std::size_t n = 0, cue = 0;
    for (std::size_t r = 0; r < pending_retime_count_; ++r) {
        const PendingRetime& p = pending_retimes_[r];
        const auto frame = static_cast<std::uint32_t>(std::max<std::int64_t>(p.frame - start, 0));
        while (cue < cue_count_ && cue_out_[cue].frame <= frame && n < cue_scratch_.size())
            cue_scratch_[n++] = cue_out_[cue++];
        // Room for the retime and every cue event still to come: a cue is never dropped for one.
        const std::size_t room = cue_scratch_.size() - n - (cue_count_ - cue);
        const std::size_t written =
            room < midi::cue_lead::retime_events
                ? 0
                : midi::cue_lead::write_retime(p.retime, frame, p.channel,
                                               std::span<midi::MidiEvent>(cue_scratch_).subspan(n));
        if (written == 0) {
            // Not sent: the stroke keeps the time the cue stream gave it last.
            for (std::size_t i = 0; i < cued_count_; ++i)
                if (cued_[i].beats == p.beats)
                    cued_[i].promised = p.promised;
            ++retimes_dropped_;
            continue;
        }
        n += written;
        ++retimes_sent_;
    }
    while (cue < cue_count_ && n < cue_scratch_.size())
        cue_scratch_[n++] = cue_out_[cue++];
    std::copy_n(cue_scratch_.begin(), n, cue_out_.begin());
    cue_count_ = n;
    pending_retime_count_ = 0;
}

void Engine::handle(const midi::MidiEvent& event, std::int64_t frame) noexcept {
    if (event.size < 3)
        return;
    const std::uint8_t type = event.bytes[0] & 0xF0;
    const std::uint8_t pitch = event.bytes[1] & 0x7F;
    const std::uint8_t velocity = event.bytes[2] & 0x7F;
    const double time = seconds(frame);
    if (type == 0x90 && velocity > 0) {
        if (!running_)
            start_phrase(time);
        else
            tracker_.observe(time);
        melody_.note_on(pitch, velocity, time);
        if (pickup_pending_ &&
            tracker_.position_at(time) >= 2.0 * phrase_bpb_ - 1.0 - kPickupSlack) {
            pickup_pending_ = false;
            detect_pickup(time);
        }
        if (cued_count_ > 0)
            retime_cued(frame);
        last_activity_ = time;
        last_onset_ = time;
        if (settings_.harmony == Harmony::listen && settings_.downbeat_window > 0.0 &&
            stroke_count_ > 0 && !strokes_[0].committed && strokes_[0].step == 0 &&
            downbeat_onset_ == -kNoTime &&
            time >= tracker_.time_of(strokes_[0].beats) - settings_.tolerance) {
            downbeat_onset_ = time;
            downbeat_token_ = music::encode_pitch(pitch + key_.shift_to_c());
        }
    } else if (type == 0x80 || type == 0x90) {
        if (melody_.note_off(pitch, time) && running_)
            last_activity_ = time;
    }
}

void Engine::start_phrase(double time) noexcept {
    running_ = true;
    phrase_bpb_ = settings_.beats_per_bar;
    TempoTrackerTuning tuning;
    tuning.onset_noise = std::max(0.005, settings_.tolerance);
    tracker_ = TempoTracker(tuning);
    // A pickup set: the first onset is that many beats before bar 1, in a partial bar 0.
    const double pickup = std::min(settings_.pickup_beats, phrase_bpb_ - 0.5);
    pickup_pending_ = pickup < 0.0;
    tracker_.start(time, settings_.tempo_bpm, phrase_bpb_, pickup > 0.0 ? -pickup : 0.0);
    phrase_start_ = time;
    melody_.clear();
    key_estimator_.clear();
    key_ = settings_.key.value_or(music::Key{});
    downbeats_ = {};
    bar_ = pickup > 0.0 ? 0 : 1;
    first_bar_ = bar_;
    detected_pickup_ = 0.0;
    steps_done_ = 0;
    pushed_ = {};
    decided_ = false;
    current_chord_.reset();
    last_played_.reset();
    current_strokes_ = 0;
    stroke_count_ = 0;
    strokes_bar_ = 0;
    bar_corrections_ = 0;
    holding_ = false;
    held_chord_.reset();
    downbeat_onset_ = -kNoTime;
    chooser_.reset();
    heard_tokens_ = {};
    template_.reset(std::nullopt);
    if (lstm_ != nullptr)
        lstm_->reset(std::nullopt);
}

void Engine::detect_pickup(double now) noexcept {
    // The metrical evidence of the bars so far: the beats each onset on a bar line lasts until
    // the next onset, for each placement of the bar line a whole number of beats on.
    const std::size_t n = melody_.collect(phrase_start_, now + 1e-9, now, scratch_);
    std::array<double, 12> evidence{};
    const int bpb = std::min(phrase_bpb_, static_cast<int>(evidence.size()));
    for (std::size_t i = 0; i + 1 < n; ++i) {
        const double position = tracker_.position_at(scratch_[i].on);
        const double beat = std::round(position);
        const double lasts = tracker_.position_at(scratch_[i + 1].on) - position;
        if (std::abs(position - beat) > 0.2 || !(lasts > 0.25))
            continue;
        const long long phase = static_cast<long long>(beat) % bpb;
        evidence[static_cast<std::size_t>((phase + bpb) % bpb)] += lasts;
    }
    std::size_t best = 0;
    for (std::size_t p = 1; p < static_cast<std::size_t>(bpb); ++p)
        if (evidence[p] > evidence[best])
            best = p;
    // Only clear evidence moves the bar clock: half as much again, and half a beat more.
    if (best == 0 || evidence[best] < kPickupEvidenceRatio * evidence[0] + 0.5)
        return;
    // The bar lines move `best` beats later: the bar being played stretches to the true bar
    // line (everything the engine schedules is a score position of the tracker).
    tracker_.shift(-static_cast<double>(best));
    detected_pickup_ = static_cast<double>(best);
}

void Engine::end_phrase(std::int64_t frame) noexcept {
    chord_stream_.release_all(frame);
    cue_stream_.release_all(frame);
    melody_.release_all(seconds(frame));
    running_ = false;
    decided_ = false;
    stroke_count_ = 0;
    cued_count_ = 0;
    holding_ = false;
    held_chord_.reset();
    current_chord_.reset();
}

double Engine::next_step_time() const noexcept {
    if (steps_done_ >= music::kStepsPerBar)
        return kNever;
    return tracker_.time_of(bar_start_beats(bar_) + (steps_done_ + 1) * step_beats());
}

double Engine::decision_time() const noexcept {
    if (decided_)
        return kNever;
    const double line = tracker_.time_of(bar_start_beats(bar_ + 1));
    return settings_.decision == DecisionMode::anticipate ? line - settings_.lead : line;
}

double Engine::stroke_commit_time(std::size_t index) const noexcept {
    const PlannedStroke& s = strokes_[index];
    const double due = std::max(tracker_.time_of(s.beats) - settings_.lead, decided_at_);
    if (s.step != 0 || settings_.harmony != Harmony::listen || !(settings_.downbeat_window > 0.0))
        return due;
    // The downbeat waits for the human's downbeat note, at most the window.
    return downbeat_onset_ != -kNoTime ? std::max(due, downbeat_onset_)
                                       : due + settings_.downbeat_window;
}

void Engine::advance_to(std::int64_t frame) noexcept {
    // Each pass runs the earliest due item; a bar has 16 steps, one decision and at most four
    // strokes, so a period longer than several bars still ends (the bound only guards bugs).
    for (int pass = 0; running_ && pass < 4096; ++pass) {
        const double limit = seconds(frame);
        double commit = kNever;
        std::size_t stroke = 0;
        for (std::size_t i = 0; i < static_cast<std::size_t>(stroke_count_); ++i)
            if (!strokes_[i].committed) {
                commit = stroke_commit_time(i);
                stroke = i;
                break;
            }
        const double step = next_step_time();
        const double decision = decision_time();
        const double silence =
            melody_.sounding(limit)
                ? last_onset_ +
                      kStuckNoteFactor * settings_.phrase_end_bars * phrase_bpb_ * tracker_.period()
                : last_activity_ + settings_.phrase_end_bars * phrase_bpb_ * tracker_.period();
        const double due = std::min({commit, step, decision, silence});
        if (!(frame_at(due) < frame))
            break;
        const std::int64_t at = std::max(frame_at(due), cursor_);
        if (due == commit) {
            commit_stroke(stroke, at);
        } else if (due == step) {
            finish_step(due);
        } else if (due == decision) {
            decide(at);
        } else {
            end_phrase(at);
            break;
        }
        if (decided_ && steps_done_ >= music::kStepsPerBar)
            start_next_bar();
    }
}

music::BarTokens Engine::tokens_of(int bar, double close_at) noexcept {
    const double start = tracker_.time_of(bar_start_beats(bar));
    const double end = tracker_.time_of(bar_start_beats(bar + 1));
    music::BarGrid grid;
    grid.start = start;
    grid.bpm = 240.0 / (end - start);
    grid.tolerance = std::min(settings_.tolerance, 0.45 * grid.step_duration());
    const std::size_t n =
        melody_.collect(start - grid.tolerance, end + grid.tolerance, close_at, scratch_);
    const int shift = key_.shift_to_c();
    for (std::size_t i = 0; i < n; ++i)
        scratch_[i].pitch =
            static_cast<std::uint8_t>(60 + ((scratch_[i].pitch + shift) % 12 + 12) % 12);
    // Well-formed by construction (finite times, releases after onsets, a positive tempo, a
    // tolerance under half a step), so tokenize_bar does not throw here.
    return music::tokenize_bar(std::span<const midi::Note>(scratch_.data(), n), grid);
}

void Engine::finish_step(double time) noexcept {
    const int step = steps_done_++;
    const bool listen = settings_.harmony == Harmony::listen;
    const bool anticipated = template_.steps() > step; // a decision already filled the bar
    if (anticipated && !listen)
        return;
    const music::Token token = tokens_of(bar_, time)[static_cast<std::size_t>(step)];
    if (listen) {
        heard_tokens_[static_cast<std::size_t>(step)] = token;
        chooser_.hear(token);
        if (step + 1 < music::kStepsPerBar)
            chooser_.enter(step + 1);
        consider_correction(time);
    }
    if (anticipated)
        return;
    pushed_[static_cast<std::size_t>(step)] = token;
    template_.push(token);
    if (lstm_ != nullptr)
        lstm_->push(token);
}

void Engine::consider_correction(double now) noexcept {
    if (!holding_ || !held_chord_ || strokes_bar_ != bar_ || bar_corrections_ >= kMaxCorrections ||
        stroke_count_ >= static_cast<int>(kMaxStrokes))
        return;
    // The first step from the next one on whose commit the lead still allows.
    int step = steps_done_;
    double beats = 0.0;
    for (;; ++step) {
        if (step > kLastCorrectionStep)
            return;
        beats = bar_start_beats(bar_) + step * step_beats();
        if (tracker_.time_of(beats) - settings_.lead >= now - 1e-9)
            break;
    }
    if (chooser_.choose(held_chord_, step - chooser_.step()) == *held_chord_)
        return;
    // A stroke still to come at or before it is re-chosen anyway.
    std::size_t at = 0;
    while (at < static_cast<std::size_t>(stroke_count_) &&
           (strokes_[at].committed || strokes_[at].beats < beats)) {
        ++at;
    }
    for (std::size_t i = 0; i < static_cast<std::size_t>(stroke_count_); ++i)
        if (!strokes_[i].committed && strokes_[i].beats <= beats + 1e-9)
            return;
    for (std::size_t i = static_cast<std::size_t>(stroke_count_); i > at; --i)
        strokes_[i] = strokes_[i - 1];
    PlannedStroke& s = strokes_[at];
    s.beats = beats;
    s.bar_end = bar_start_beats(bar_ + 1);
    s.step = step;
    s.correction = true;
    s.committed = false;
    ++stroke_count_;
    ++bar_corrections_;
}

void Engine::decide(std::int64_t frame) noexcept {
    decided_ = true;
    decided_at_ = seconds(frame);
    BarReport r;
    r.bar = bar_ + 1;
    r.decided = frame;
    r.steps_seen = template_.steps();
    if (r.steps_seen < music::kStepsPerBar) {
        // Anticipation: the steps not yet heard hold what sounds now (open notes run on to the
        // bar line, released ones leave rests).
        const music::BarTokens held = tokens_of(bar_, tracker_.time_of(bar_start_beats(bar_ + 1)));
        for (int s = r.steps_seen; s < music::kStepsPerBar; ++s) {
            pushed_[static_cast<std::size_t>(s)] = held[static_cast<std::size_t>(s)];
            template_.push(held[static_cast<std::size_t>(s)]);
            if (lstm_ != nullptr)
                lstm_->push(held[static_cast<std::size_t>(s)]);
        }
    }
    model::ChordModel& m = active_model();
    r.used_lstm = &m == lstm_;
    if (settings_.harmony == Harmony::listen) {
        const std::optional<BarMemory::Recalled> recalled = memory_.recall(pushed_, r.steps_seen);
        chooser_.expect_next_bar(recalled ? std::optional(recalled->tokens) : std::nullopt);
        chooser_.expect_next_chord(recalled ? recalled->chord : std::nullopt);
    }
    r.tokens = pushed_;
    r.played = !is_rest_bar(pushed_) && bar_ >= 1; // bar 1 has no chord, after a pickup neither
    r.probabilities = m.probabilities();
    r.chord =
        settings_.harmony == Harmony::listen
            ? chooser_.choose(sounding(), music::kStepsPerBar - chooser_.step(), &r.probabilities)
            : m.chord();
    r.key = key_;
    r.keys = voiced(r.chord, settings_.octave, key_);
    r.pitch_variation = music::pitch_variation(pushed_);
    r.strokes =
        settings_.strokes > 0 ? settings_.strokes : music::keystrokes_per_bar(r.pitch_variation);
    r.bpm = tracker_.bpm();
    const double line = tracker_.time_of(bar_start_beats(bar_ + 1));
    r.bar_line = frame_at(line);
    const double bar_start = tracker_.time_of(bar_start_beats(bar_));
    const double mean_velocity =
        melody_.mean_velocity(bar_start - settings_.tolerance, line - settings_.tolerance);
    r.velocity = static_cast<std::uint8_t>(
        std::clamp(settings_.velocity > 0
                       ? settings_.velocity
                       : (mean_velocity > 0.0 ? static_cast<int>(std::lround(mean_velocity)) : 80),
                   1, 127));

    // Plan the strokes of the next bar (committed later, each `lead` before it sounds).
    stroke_count_ = 0;
    strokes_bar_ = bar_ + 1;
    bar_corrections_ = 0;
    downbeat_onset_ = -kNoTime;
    if (r.played) {
        const music::StrokeSteps steps = music::stroke_steps(r.strokes);
        for (int i = 0; i < steps.count; ++i) {
            PlannedStroke& s = strokes_[static_cast<std::size_t>(i)];
            s.step = steps.step[static_cast<std::size_t>(i)];
            s.beats = bar_start_beats(bar_ + 1) + s.step * step_beats();
            s.bar_end = bar_start_beats(bar_ + 2);
            s.correction = false;
            s.committed = false;
            r.stroke_frames[static_cast<std::size_t>(i)] =
                frame_at(std::max(tracker_.time_of(s.beats), decided_at_ + settings_.lead));
        }
        stroke_count_ = steps.count;
        if (settings_.harmony == Harmony::listen)
            find_downbeat_note(line);
    } else if (holding_) {
        // The next bar rests: the last stroke ends before its bar line.
        // The cue keeps mirroring the chord `lead` earlier, but cannot end before now.
        const std::int64_t gap = frame_at(settings_.release_gap);
        const std::int64_t release = std::max(frame, r.bar_line - gap);
        for (const std::uint8_t key : held_keys_) {
            chord_stream_.move_release(held_channel_, key, release);
            cue_stream_.shorten_release(held_channel_, key,
                                        std::max(frame, release - frame_at(settings_.lead)));
        }
        holding_ = false;
        held_chord_.reset();
    }

    // The key for the next bar's tokens, when it is estimated.
    if (!settings_.key) {
        const std::size_t n = melody_.collect(bar_start, line, seconds(frame), scratch_);
        key_estimator_.add(std::span<const midi::Note>(scratch_.data(), n), bar_start, line);
    }
    next_ = r;
    if (!reports_.try_push(r))
        ++reports_dropped_;
}

void Engine::find_downbeat_note(double line) noexcept {
    // A downbeat note that came before the decision (on time, or early within the tolerance).
    const double from = line - settings_.tolerance;
    const double now = decided_at_;
    if (now < from)
        return;
    const std::size_t n = melody_.collect(from, now + 1e-9, now, scratch_);
    for (std::size_t i = 0; i < n; ++i)
        if (scratch_[i].on >= from && scratch_[i].on <= now) {
            downbeat_onset_ = scratch_[i].on;
            downbeat_token_ = music::encode_pitch(scratch_[i].pitch + key_.shift_to_c());
            return;
        }
}

music::Chord Engine::stroke_chord(std::size_t index) const noexcept {
    if (settings_.harmony != Harmony::listen)
        return next_.chord;
    const PlannedStroke& s = strokes_[index];
    const music::Token also =
        index == 0 && downbeat_onset_ != -kNoTime ? downbeat_token_ : music::kRest;
    // Steps from what the chooser has reached to the stroke's step (committed `lead` early).
    const int ahead = (strokes_bar_ - bar_) * music::kStepsPerBar + s.step - chooser_.step();
    // Against the chord sounding, or, with none, the one decided for the bar (the cue announced
    // it): another must pay the change cost either way.
    const std::optional<music::Chord> reference =
        holding_ ? held_chord_ : std::optional<music::Chord>(next_.chord);
    return chooser_.choose(reference, std::max(ahead, 0),
                           strokes_bar_ > bar_ ? &next_.probabilities : nullptr, also);
}

void Engine::commit_stroke(std::size_t index, std::int64_t frame) noexcept {
    PlannedStroke& s = strokes_[index];
    s.committed = true;
    const std::int64_t lead = frame_at(settings_.lead);
    const std::int64_t sound = std::max(frame_at(tracker_.time_of(s.beats)), frame + lead);
    music::Chord chord = stroke_chord(index);
    // The arm is given `lead` for a stroke and the switch to its chord (its required lead): a
    // stroke that sounds sooner after the one before keeps that one's chord.
    if (holding_ && held_chord_ && chord != *held_chord_ && sound - held_sound_ < lead)
        chord = *held_chord_;
    if (s.correction && holding_ && held_chord_ == chord)
        return; // what was heard since no longer calls for it
    if (holding_ && held_chord_ && *held_chord_ != chord && index > 0)
        ++rechosen_;
    if (s.correction)
        ++corrections_total_;
    const std::array<std::uint8_t, 3> keys =
        chord == next_.chord ? next_.keys : voiced(chord, settings_.octave, next_.key);
    // Until the next stroke is committed, the notes last to the next stroke's step, or the bar's
    // end, minus the release gap.
    const double next_beats =
        index + 1 < static_cast<std::size_t>(stroke_count_) ? strokes_[index + 1].beats : s.bar_end;
    const std::int64_t until = frame_at(tracker_.time_of(next_beats));
    const std::int64_t interval = std::max<std::int64_t>(until - sound, 2);
    const std::int64_t gap = std::min(frame_at(settings_.release_gap), interval / 2);
    if (holding_) {
        for (const std::uint8_t key : held_keys_) {
            chord_stream_.move_release(held_channel_, key, sound - gap);
            cue_stream_.move_release(held_channel_, key, frame - gap);
        }
    }
    const auto channel = static_cast<std::uint8_t>(settings_.channel);
    for (const std::uint8_t key : keys) {
        chord_stream_.schedule_note(sound, sound + interval - gap, channel, key, next_.velocity);
        cue_stream_.schedule_note(frame, frame + interval - gap, channel, key, next_.velocity);
    }
    // Cued ahead, it may be retimed until it sounds (at the bar line the chord sounds `lead` after
    // its beat by design: nothing to retime).
    if (lead > 0 && settings_.decision == DecisionMode::anticipate) {
        if (cued_count_ == cued_.size()) { // the oldest has sounded long since
            std::copy(cued_.begin() + 1, cued_.end(), cued_.begin());
            --cued_count_;
        }
        cued_[cued_count_++] = {
            s.beats, seconds(frame) + midi::cue_lead::milliseconds(settings_.lead) / 1000.0,
            channel};
    }
    held_keys_ = keys;
    held_channel_ = channel;
    held_sound_ = sound;
    holding_ = true;
    held_chord_ = chord;
    if (strokes_bar_ == bar_)
        current_chord_ = chord;
    if (s.step == 0 && !s.correction)
        downbeats_[static_cast<std::size_t>(strokes_bar_ & 1)] = {strokes_bar_, chord};
}

void Engine::start_next_bar() noexcept {
    if (settings_.harmony == Harmony::listen) {
        // The bar is remembered with the chord struck on its downbeat, so that the passage,
        // played again, is played with it again.
        const DownbeatChord& d = downbeats_[static_cast<std::size_t>(bar_ & 1)];
        memory_.remember(heard_tokens_, bar_ == first_bar_,
                         d.bar == bar_ ? std::optional<music::Chord>(d.chord) : std::nullopt);
        heard_tokens_ = {};
    }
    ++bar_;
    steps_done_ = 0;
    decided_ = false;
    pushed_ = {};
    if (next_.played) {
        current_chord_ = next_.chord;
        last_played_ = next_.chord;
    } else {
        current_chord_.reset();
    }
    current_strokes_ = next_.strokes;
    if (settings_.harmony == Harmony::listen)
        chooser_.enter(0, next_.played ? &next_.probabilities : nullptr);
    template_.reset(last_played_);
    if (lstm_ != nullptr)
        lstm_->reset(last_played_);
    key_ = settings_.key ? *settings_.key : key_estimator_.estimate();
}

} // namespace duet::accompany
