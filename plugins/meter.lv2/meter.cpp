#include "meter.hpp"

#include "meter_uris.hpp"
#include "note_ons.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include <lv2/atom/atom.h>
#include <lv2/midi/midi.h>

namespace duet::plugins::meter {

namespace {
using metrics::Voice;

constexpr int respond_attempts = 1000;
constexpr auto respond_retry_interval = std::chrono::milliseconds(1);

LV2_URID map_uri(const LV2_URID_Map& map, const char* uri) {
    return map.map(map.handle, uri);
}

float value_or_zero(const metrics::Metric& metric, unsigned bit, unsigned& valid) noexcept {
    if (!metric)
        return 0.0f;
    valid |= bit;
    return static_cast<float>(metric.value_or(0.0));
}
} // namespace

// ---- pending bars -----------------------------------------------------------------------------

void Meter::PendingBars::pop() noexcept {
    head_ = (head_ + 1) % slots_.size();
    --count_;
}

void Meter::PendingBars::push(std::size_t bar) noexcept {
    if (count_ == slots_.size())
        pop();
    slots_[(head_ + count_) % slots_.size()] = bar;
    ++count_;
}

// ---- life cycle ---------------------------------------------------------------------------------

Meter::Meter(double sample_rate, const LV2_URID_Map& map, const LV2_Worker_Schedule* schedule)
    : sample_rate_(sample_rate), schedule_(schedule),
      atom_sequence_(map_uri(map, LV2_ATOM__Sequence)),
      midi_event_(map_uri(map, LV2_MIDI__MidiEvent)),
      analyzer_(std::make_unique<metrics::Analyzer>(analyzer_config(GridSettings{}))),
      requested_settings_(active_settings_), messages_(map), clock_(map) {}

Meter::~Meter() = default;

void Meter::connect(std::uint32_t port, void* data) noexcept {
    if (port < port_count)
        ports_[port] = data;
}

void Meter::activate() {
    const GridSettings wanted = wanted_settings();
    if (wanted != active_settings_) {
        analyzer_ = std::make_unique<metrics::Analyzer>(analyzer_config(wanted));
        active_settings_ = wanted;
    }
    if (!rebuild_pending_)
        requested_settings_ = active_settings_;
    frame_ = 0;
    clock_.reset();
    reset_was_high_ = control(port_reset, 0.0f) > 0.5f;
    start_take();
}

void Meter::start_take() noexcept {
    analyzer_->reset();
    pending_.clear();
    next_bar_ = 1;
    announce_reset_ = true;
}

// ---- controls -----------------------------------------------------------------------------------

float Meter::control(PortIndex port, float fallback) const noexcept {
    const auto* value = static_cast<const float*>(ports_[port]);
    return value != nullptr ? *value : fallback;
}

GridSettings Meter::wanted_settings() const noexcept {
    const GridSettings defaults;
    return grid_settings(control(port_tempo, static_cast<float>(defaults.tempo_bpm)),
                         control(port_beats_per_bar, static_cast<float>(defaults.beats_per_bar)),
                         control(port_tolerance, static_cast<float>(defaults.heavy_beat_tolerance)),
                         control(port_grid, defaults.follow_human ? grids::follow : grids::steady));
}

void Meter::set_output(PortIndex port, float value) noexcept {
    if (auto* out = static_cast<float*>(ports_[port]))
        *out = value;
}

// ---- worker -------------------------------------------------------------------------------------

void Meter::request_rebuild(const GridSettings& settings) noexcept {
    const RebuildRequest request{settings, retired_.get()};
    if (schedule_->schedule_work(schedule_->handle, sizeof request, &request) != LV2_WORKER_SUCCESS)
        return;                            // the host's queue is full: ask again next cycle
    static_cast<void>(retired_.release()); // the worker deletes it
    requested_settings_ = settings;
    rebuild_pending_ = true;
}

LV2_Worker_Status Meter::work(LV2_Worker_Respond_Function respond, LV2_Worker_Respond_Handle handle,
                              std::uint32_t size, const void* data) noexcept {
    if (size != sizeof(RebuildRequest))
        return LV2_WORKER_ERR_UNKNOWN;
    const auto& request = *static_cast<const RebuildRequest*>(data);
    delete request.retired;
    RebuildResponse response{request.settings, nullptr};
    try {
        response.analyzer = new metrics::Analyzer(analyzer_config(request.settings));
    } catch (...) {
        response.analyzer = nullptr; // out of memory: the current Analyzer stays
    }
    // The audio thread waits for this answer before it asks again, so give a full response queue
    // (drained every cycle) time to empty rather than drop the answer.
    for (int attempt = 0; attempt < respond_attempts; ++attempt) {
        if (respond(handle, sizeof response, &response) == LV2_WORKER_SUCCESS)
            return LV2_WORKER_SUCCESS;
        std::this_thread::sleep_for(respond_retry_interval);
    }
    delete response.analyzer; // new settings now wait for the next activate()
    return LV2_WORKER_ERR_NO_SPACE;
}

LV2_Worker_Status Meter::work_response(std::uint32_t size, const void* data) noexcept {
    if (size != sizeof(RebuildResponse))
        return LV2_WORKER_ERR_UNKNOWN;
    const auto& response = *static_cast<const RebuildResponse*>(data);
    rebuild_pending_ = false;
    requested_settings_ = response.settings;
    if (response.analyzer == nullptr)
        return LV2_WORKER_SUCCESS;
    // retired_ is empty here: the request that led to this response took it.
    retired_ = std::move(analyzer_);
    analyzer_.reset(response.analyzer);
    active_settings_ = response.settings;
    start_take();
    return LV2_WORKER_SUCCESS;
}

// ---- the cycle ----------------------------------------------------------------------------------

void Meter::run(std::uint32_t frames) noexcept {
    const bool reset_high = control(port_reset, 0.0f) > 0.5f;
    if (reset_high && !reset_was_high_)
        start_take();
    reset_was_high_ = reset_high;

    if (schedule_ != nullptr && !rebuild_pending_) {
        const GridSettings wanted = wanted_settings();
        if (wanted != requested_settings_)
            request_rebuild(wanted);
    }

    // Cycles the host's clock moved on without this plugin (a skipped cycle): the notes of both
    // players are stamped in that clock, so the meter's time moves on with it.
    const std::int64_t skipped =
        clock_.skipped(static_cast<const LV2_Atom_Sequence*>(ports_[port_human_in]),
                       static_cast<std::int64_t>(frame_));
    frame_ += static_cast<std::uint64_t>(skipped);
    feed_note_ons(frames);
    analyzer_->advance(static_cast<double>(frame_ + frames) / sample_rate_);

    messages_.begin(static_cast<LV2_Atom_Sequence*>(ports_[port_notify]),
                    frames > 0 ? frames - 1 : 0);
    if (announce_reset_ && messages_.write_reset())
        announce_reset_ = false;
    if (!announce_reset_)
        announce_bars();
    messages_.end();

    write_outputs();
    frame_ += frames;
}

void Meter::onset(Voice voice, std::int64_t frame, std::uint32_t frames) noexcept {
    // Stamps outside the cycle are the host's error; keep them inside so time never runs back.
    const std::int64_t last = frames > 0 ? std::int64_t{frames} - 1 : 0;
    const auto offset = static_cast<std::uint64_t>(std::clamp<std::int64_t>(frame, 0, last));
    analyzer_->add_onset(voice, static_cast<double>(frame_ + offset) / sample_rate_);
}

void Meter::feed_note_ons(std::uint32_t frames) noexcept {
    const auto* human = static_cast<const LV2_Atom_Sequence*>(ports_[port_human_in]);
    const auto* partner = static_cast<const LV2_Atom_Sequence*>(ports_[port_partner_in]);
    const auto* piano = static_cast<const LV2_Atom_Sequence*>(ports_[port_piano_in]);

    if (control(port_mode, modes::two_inputs) >= 0.5f) {
        const auto split_key =
            static_cast<int>(std::lround(std::clamp(control(port_split_key, 60.0f), 0.0f, 127.0f)));
        for (NoteOnCursor notes(piano, atom_sequence_, midi_event_); !notes.done(); notes.next())
            onset(notes.key() >= split_key ? Voice::human : Voice::partner, notes.frame(), frames);
        return;
    }
    // The Analyzer wants both voices in time order: merge the two inputs by frame.
    NoteOnCursor h(human, atom_sequence_, midi_event_);
    NoteOnCursor p(partner, atom_sequence_, midi_event_);
    while (!h.done() || !p.done()) {
        if (!h.done() && (p.done() || h.frame() <= p.frame())) {
            onset(Voice::human, h.frame(), frames);
            h.next();
        } else {
            onset(Voice::partner, p.frame(), frames);
            p.next();
        }
    }
}

void Meter::announce_bars() noexcept {
    while (!pending_.empty()) {
        const metrics::BarResult bar = analyzer_->bar(pending_.front());
        if (bar.phase_difference.reason() == metrics::Reason::not_yet_known ||
            !messages_.write_bar(bar))
            break;
        pending_.pop();
    }
    for (;;) {
        const metrics::BarResult bar = analyzer_->bar(next_bar_);
        if (!bar.complete || !messages_.write_bar(bar))
            break;
        if (bar.phase_difference.reason() == metrics::Reason::not_yet_known)
            pending_.push(next_bar_);
        ++next_bar_;
    }
}

void Meter::write_outputs() noexcept {
    const metrics::Summary summary = analyzer_->summary();
    unsigned valid = 0;
    const metrics::Metric last_gap =
        summary.bars_complete > 0 ? analyzer_->bar(summary.bars_complete).time_gap
                                  : metrics::Metric::unavailable(metrics::Reason::not_yet_known);
    set_output(port_last_tg, value_or_zero(last_gap, valid_bits::last_tg, valid));
    set_output(port_mean_abs_tg,
               value_or_zero(summary.mean_abs_time_gap, valid_bits::mean_abs_tg, valid));
    set_output(port_si, value_or_zero(summary.phase_locking, valid_bits::si, valid));
    set_output(port_mae, value_or_zero(summary.mae, valid_bits::mae, valid));
    set_output(port_sae, value_or_zero(summary.sae, valid_bits::sae, valid));
    set_output(port_entropy, value_or_zero(summary.entropy, valid_bits::entropy, valid));
    set_output(port_bars_measured, static_cast<float>(summary.bars_measured));
    set_output(port_valid, static_cast<float>(valid));
}

} // namespace duet::plugins::meter
