#pragma once

#include "engine/rehearsal.hpp"
#include "engine/take.hpp"
#include "midi/note.hpp"

#include <cstddef>
#include <deque>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

namespace duet::engine {

/// The rehearsal's transport, as the window's buttons drive it: start and stop the built-in
/// player, reset the accompanist's phrase, record a take and export it. It also keeps the last
/// seconds of both voices for a live piano roll.
///
/// Both voices are recorded all along by a TakeRecorder (what feeds the accompanist, and its
/// chords); record() marks where a take begins (now, or the player's start when play() follows
/// while recording), stop_recording() where it ends. Outside a take only the last
/// kMonitorSeconds are kept.
///
/// Threads: the owner's (the GUI's), which calls poll() regularly (the window's timer). The
/// rehearsal must outlive the transport.
class Transport {
public:
    /// Seconds of both voices kept outside a take (the piano roll shows less).
    static constexpr double kMonitorSeconds = 30.0;

    /// Opens the recorder when the rehearsal has an accompanist (else there is nothing to record
    /// and record() throws). Throws jack::JackError when JACK refuses.
    explicit Transport(Rehearsal& rehearsal);
    ~Transport();
    Transport(const Transport&) = delete;
    Transport& operator=(const Transport&) = delete;

    bool has_player() const { return rehearsal_.player() != nullptr; }
    bool can_record() const { return recorder_ != nullptr; }

    /// Starts the player `delay` seconds from now (again from the beginning when it plays).
    /// Throws std::logic_error without a player.
    void play(double delay = 0.3);
    /// Stops the player, releasing its notes. Throws std::logic_error without a player.
    void stop();
    /// Whether the player is playing (started and neither finished nor stopped).
    bool playing() const;
    /// Ends the accompanist's phrase now (its reset trigger): its chords are released and the
    /// human's next note is beat 1 of bar 1. Does nothing without an accompanist.
    void reset_phrase();

    /// Begins a take now, forgetting what was recorded before. Throws std::logic_error when
    /// there is nothing to record.
    void record();
    /// Ends the take; last_take() then holds it.
    void stop_recording();
    bool recording() const { return recording_; }
    /// Whether there is a take to export: one in progress or one taken (cheap, unlike take()).
    bool has_take() const { return recording_ || last_take_.has_value(); }
    /// The take in progress (while recording) or the last one taken; nullopt before any.
    std::optional<RecordedTake> take();
    /// Writes take() into `dir` (write_take: MIDI, JSON, WAV). Throws std::logic_error when there
    /// is no take, std::runtime_error when a file cannot be written.
    TakeFiles export_take(const std::filesystem::path& dir);

    /// Drains the recorders, follows repatching, drops the reset trigger once applied, and
    /// forgets what lies beyond kMonitorSeconds outside a take.
    void poll();

    /// Both voices over the last `seconds`, in seconds on the monitor's clock, and where "now"
    /// is on it (a note still sounding has off == on).
    struct Monitor {
        std::vector<midi::Note> human;
        std::vector<midi::Note> partner;
        double now = 0.0;
    };
    Monitor monitor(double seconds);

private:
    Rehearsal& rehearsal_;
    std::unique_ptr<TakeRecorder> recorder_;
    jack_nframes_t origin_ = 0;     ///< the monitor clock's zero, a frame time
    jack_nframes_t take_start_ = 0; ///< where the take in progress began
    bool recording_ = false;
    bool start_take_with_player_ = false;
    bool reset_pending_ = false;
    std::optional<RecordedTake> last_take_;
};

} // namespace duet::engine
