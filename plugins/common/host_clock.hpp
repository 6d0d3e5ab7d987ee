#pragma once

#include <cstdint>

#include <lv2/atom/atom.h>
#include <lv2/urid/urid.h>

namespace duet::plugins {

/// Follows the host's clock through the time:Position objects it writes into an input sequence
/// (atom:supports time:Position). A plugin counts its time in the frames it runs; when the host's
/// clock moves on by frames the plugin never ran (cycles the audio driver skipped, periods the
/// host left out), the host says where its clock is (time:frame) and the plugin moves its own
/// count on by as much. So a plugin that measures the time between notes stamped by other clients
/// keeps their clock.
///
/// Only a running clock counts (time:speed absent or not 0: a stopped transport says nothing of
/// time passing). A clock that goes back (a transport moved back) is taken as the new reference:
/// the plugin's time never runs back. Real-time safe: no allocation, no lock.
class HostClock {
public:
    explicit HostClock(const LV2_URID_Map& map) noexcept;

    /// Frames the host's clock has moved on, in the period about to run, past the frames this
    /// plugin has run (`processed`, its count at the period's first frame), read from the
    /// positions in `sequence` (which may be null). 0 without a position, at the first one, or
    /// when the clock went back. The plugin adds it to its count.
    /// The sequence may be aligned to 4 bytes only.
    std::int64_t skipped(const LV2_Atom_Sequence* sequence, std::int64_t processed) noexcept;

    /// Forgets the reference (activation: the next position is the first).
    void reset() noexcept { known_ = false; }

private:
    LV2_URID sequence_;
    LV2_URID object_;
    LV2_URID blank_;
    LV2_URID position_;
    LV2_URID frame_;
    LV2_URID speed_;
    LV2_URID long_;
    LV2_URID float_;
    LV2_URID double_;
    LV2_URID int_;
    bool known_ = false;
    std::int64_t offset_ = 0; ///< the host's frame minus this plugin's count
    /// An object event's atom, copied out aligned (a position is 64 bytes; larger objects are
    /// not positions worth reading).
    std::uint64_t object_copy_[32] = {};
};

} // namespace duet::plugins
