#include "engine/transport.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace duet::engine {

namespace acc = duet::plugins::accompanist;

namespace {

/// Drops what lies before the take's start (a keyboard played between the Record press and the
/// player's start).
void drop_before_zero(std::vector<midi::Note>& notes) {
    notes.erase(
        std::remove_if(notes.begin(), notes.end(), [](const midi::Note& n) { return n.on < 0.0; }),
        notes.end());
}

} // namespace

Transport::Transport(Rehearsal& rehearsal) : rehearsal_(rehearsal) {
    if (rehearsal_.accompanist()) {
        recorder_ = std::make_unique<TakeRecorder>(rehearsal_);
        origin_ = recorder_->now();
    }
}

Transport::~Transport() = default;

void Transport::play(double delay) {
    const jack_nframes_t start = rehearsal_.start_player(delay);
    if (recording_ && start_take_with_player_) {
        take_start_ = start;
        start_take_with_player_ = false;
    }
}

void Transport::stop() {
    if (!rehearsal_.player())
        throw std::logic_error("this session has no player");
    rehearsal_.player()->stop();
}

bool Transport::playing() const {
    const jack::MidiPlayer* player = rehearsal_.player();
    return player != nullptr && player->start_frame() && !player->finished();
}

void Transport::reset_phrase() {
    host::JackInstance* accompanist = rehearsal_.accompanist();
    if (accompanist == nullptr)
        return;
    accompanist->set_control(acc::symbols::reset, 1.0f);
    reset_pending_ = true;
}

void Transport::record() {
    if (!recorder_)
        throw std::logic_error("this session has no accompanist: there is nothing to record");
    take_start_ = recorder_->now();
    recorder_->forget_before(take_start_);
    recording_ = true;
    // A take begun before the player starts is timed from the player's start.
    start_take_with_player_ = rehearsal_.player() != nullptr && !playing();
    last_take_.reset();
}

void Transport::stop_recording() {
    if (!recording_)
        return;
    last_take_ = take();
    recording_ = false;
}

std::optional<RecordedTake> Transport::take() {
    if (!recording_)
        return last_take_;
    RecordedTake now = recorder_->take(take_start_);
    drop_before_zero(now.melody);
    drop_before_zero(now.chords);
    return now;
}

TakeFiles Transport::export_take(const std::filesystem::path& dir) {
    const std::optional<RecordedTake> current = take();
    if (!current)
        throw std::logic_error("no take has been recorded yet");
    return write_take(*current, dir);
}

void Transport::poll() {
    if (reset_pending_) {
        host::JackInstance* accompanist = rehearsal_.accompanist();
        // The rise has reached the plugin once its control queue is empty: drop it again.
        if (accompanist != nullptr && accompanist->pending_control_changes() == 0) {
            accompanist->set_control(acc::symbols::reset, 0.0f);
            reset_pending_ = false;
        }
    }
    if (!recorder_)
        return;
    recorder_->poll();
    if (!recording_) {
        const auto keep =
            static_cast<jack_nframes_t>(std::lround(kMonitorSeconds * recorder_->sample_rate()));
        recorder_->forget_before(recorder_->now() - keep);
    }
}

Transport::Monitor Transport::monitor(double seconds) {
    Monitor m;
    if (!recorder_)
        return m;
    recorder_->notes(origin_, m.human, m.partner);
    const double rate = recorder_->sample_rate();
    m.now = static_cast<double>(static_cast<std::int32_t>(recorder_->now() - origin_)) / rate;
    const auto old = [&](const midi::Note& n) {
        return (n.off > n.on ? n.off : m.now) < m.now - seconds;
    };
    for (auto* voice : {&m.human, &m.partner})
        voice->erase(std::remove_if(voice->begin(), voice->end(), old), voice->end());
    return m;
}

} // namespace duet::engine
