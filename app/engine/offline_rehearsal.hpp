#pragma once

#include "engine/arm_link.hpp"
#include "engine/performance.hpp"
#include "engine/server.hpp"
#include "engine/session.hpp"
#include "engine/take.hpp"
#include "host/offline_graph.hpp"
#include "host/world.hpp"

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace duet::engine {

/// How to open a session offline.
struct OfflineOptions {
    /// The LV2 search path; empty: duet::paths::lv2_path(), as Rehearsal.
    std::optional<std::string> lv2_path;
    /// The folder relative paths in the session (the melody, the soundfont) are taken from.
    std::filesystem::path base_dir;
    double sample_rate = 48000.0;
    std::uint32_t block_length = 256; ///< frames a period
    Say say;                          ///< progress and warnings; empty: quiet
};

/// A session played by the offline backend, faster than real time: the same plugins, state,
/// controls, bypass and connections as Rehearsal opens on JACK (apply_entry,
/// default_connections), the same arm rules (derive_arm_link: the lead the arm needs, the
/// partner heard and measured), and the built-in player as a source playing the same
/// performance (perform). What differs is the clock: OfflineGraph's, from 0, period by period.
///
/// The session's connections to what the offline graph does not have (the synth, the sound
/// card, a keyboard) are left out and said; the synth is rendered from the take instead
/// (write_take). The robot runs free-wheeling: its arm is the simulation on the graph's clock,
/// whatever the session's mode, and in robot mode its keys stand for the piano's.
class OfflineRehearsal {
public:
    /// Throws what Rehearsal throws for a session that cannot open (a plugin that is not
    /// installed, a state or control that does not apply, a melody that cannot be read), or
    /// std::invalid_argument for a session without a player.
    OfflineRehearsal(const Session& session, OfflineOptions options);
    ~OfflineRehearsal();
    OfflineRehearsal(const OfflineRehearsal&) = delete;
    OfflineRehearsal& operator=(const OfflineRehearsal&) = delete;

    host::OfflineGraph& graph() { return *graph_; }
    host::Instance* accompanist() const;
    host::Instance* robot() const;
    host::Instance* meter() const;
    const Performance& performance() const { return played_; }
    const ArmLinkState& arm_link() const { return arm_; }
    /// The player's start frame on the graph's clock.
    std::int64_t start_frame() const { return start_; }

    /// Plays the performance to its end and `tail` s beyond (the last chord's release, the
    /// meter's last window), and returns the take: times from the player's start, as a live
    /// take's (TakeRecorder::take), with the meter's per-bar messages.
    RecordedTake play(double tail = 4.0);

private:
    host::Instance* first(const char* uri) const;
    void say(const std::string& line) const;
    std::filesystem::path resolve(const std::string& path) const;
    void connect_if_possible(const std::string& source, const std::string& destination);
    void follow_arm();

    Session session_;
    OfflineOptions options_;
    Performance played_;
    std::unique_ptr<host::World> world_;
    std::unique_ptr<host::OfflineGraph> graph_;
    std::string player_port_;
    std::int64_t start_ = 0;
    ArmLinkState arm_;
    std::filesystem::path soundfont_;
};

} // namespace duet::engine
