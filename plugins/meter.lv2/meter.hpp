#pragma once

#include "bar_messages.hpp"
#include "common/host_clock.hpp"
#include "metrics/analyzer.hpp"
#include "ports.hpp"
#include "settings.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>

#include <lv2/atom/atom.h>
#include <lv2/urid/urid.h>
#include <lv2/worker/worker.h>

namespace duet::plugins::meter {

/// One instance of the Duet Meter: feeds the note-ons of its MIDI inputs to a metrics::Analyzer
/// at their exact times (frame counter / sample rate, from activation) and reports the results on
/// its control outputs and as atom objects on `notify` (meter_uris.hpp).
///
/// Threads: the constructor, activate() and work() may allocate; run() and work_response() run
/// on the audio thread and do not allocate, lock, do I/O or throw. The grid settings (tempo,
/// beats per bar, tolerance) size nothing but are fixed in an Analyzer at construction, so a
/// change is applied by building a new Analyzer: in work() on the host's worker thread when the
/// host offers work:schedule, else at the next activate(). Either way it starts a new take.
class Meter {
public:
    /// Throws std::bad_alloc when the Analyzer's storage cannot be had.
    Meter(double sample_rate, const LV2_URID_Map& map, const LV2_Worker_Schedule* schedule);
    ~Meter();

    Meter(const Meter&) = delete;
    Meter& operator=(const Meter&) = delete;

    void connect(std::uint32_t port, void* data) noexcept;
    /// Starts a new take at frame 0, first applying changed grid settings. Throws (keeping the
    /// current Analyzer) when a new one cannot be built.
    void activate();
    void run(std::uint32_t frames) noexcept;

    /// Worker thread: deletes the Analyzer retired last time and builds the requested one. When
    /// the host's response queue is full it retries for up to a second.
    LV2_Worker_Status work(LV2_Worker_Respond_Function respond, LV2_Worker_Respond_Handle handle,
                           std::uint32_t size, const void* data) noexcept;
    /// Audio thread: swaps in the Analyzer work() built.
    LV2_Worker_Status work_response(std::uint32_t size, const void* data) noexcept;

private:
    struct RebuildRequest {
        GridSettings settings;
        metrics::Analyzer* retired; ///< for the worker to delete (may be null)
    };
    struct RebuildResponse {
        GridSettings settings;
        metrics::Analyzer* analyzer; ///< null when it could not be built
    };

    /// Bars announced without their phase difference, waiting to be sent again. Bars settle
    /// within about a bar, so a few slots suffice; when full, the oldest is dropped.
    class PendingBars {
    public:
        bool empty() const noexcept { return count_ == 0; }
        std::size_t front() const noexcept { return slots_[head_]; }
        void pop() noexcept;
        void push(std::size_t bar) noexcept;
        void clear() noexcept { head_ = count_ = 0; }

    private:
        std::array<std::size_t, 16> slots_{};
        std::size_t head_ = 0;
        std::size_t count_ = 0;
    };

    float control(PortIndex port, float fallback) const noexcept;
    GridSettings wanted_settings() const noexcept;
    void start_take() noexcept;
    void request_rebuild(const GridSettings& settings) noexcept;
    void feed_note_ons(std::uint32_t frames) noexcept;
    void onset(metrics::Voice voice, std::int64_t frame, std::uint32_t frames) noexcept;
    void announce_bars() noexcept;
    void write_outputs() noexcept;
    void set_output(PortIndex port, float value) noexcept;

    const double sample_rate_;
    const LV2_Worker_Schedule* const schedule_; ///< null: settings apply at activate()
    const LV2_URID atom_sequence_;
    const LV2_URID midi_event_;
    std::array<void*, port_count> ports_{};

    GridSettings active_settings_; ///< those analyzer_ was built with
    std::unique_ptr<metrics::Analyzer> analyzer_;
    GridSettings requested_settings_;            ///< those of analyzer_ or of the one being built
    std::unique_ptr<metrics::Analyzer> retired_; ///< replaced, handed to the next work() to delete
    bool rebuild_pending_ = false;

    BarMessageWriter messages_;
    PendingBars pending_;
    std::size_t next_bar_ = 1;    ///< next bar to announce when it completes
    bool announce_reset_ = true;  ///< a new take has begun and notify has not said so yet
    bool reset_was_high_ = false; ///< reset trigger level in the last cycle
    std::uint64_t frame_ = 0;     ///< frames since activation, the host's clock's skips included
    HostClock clock_;             ///< the host's clock, from the positions on human_in
};

} // namespace duet::plugins::meter
