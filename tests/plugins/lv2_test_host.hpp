#pragma once

#include "host/instance.hpp"
#include "host/world.hpp"
#include "queued_port_io.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <ostream>
#include <span>
#include <string>
#include <vector>

#include <lilv/lilv.h>
#include <lv2/urid/urid.h>

namespace duet::test {

/// The plugin tests' host: the product's own (host::World, host::Instance), so that features,
/// URID map, worker, log and state are the product's, run by a backend of the test's
/// (QueuedPortIo) in fixed periods on a clock of the test's, which starts at frame 0. The plugin
/// is instantiated and activated at construction, from the bundles on $LV2_PATH (set to the build
/// tree's lv2/ folder when empty).
///
/// It runs live (host::Pace::live): the worker works on its own thread, as in JACK, and every
/// Instance::process call is made inside a CountAllocations window of the calling thread, so
/// allocations() counts what the plugin allocates on its audio thread, not what its work()
/// allocates on the worker's. A response reaches the plugin after the run of the first period
/// that begins once it was worked (wait_for_work() waits for it to be).
class Lv2TestHost {
public:
    using OutputAtom = test::OutputAtom;

    struct Options {
        double sample_rate = 48000.0;
        /// Frames of every period: the plugin is told its block length, which is fixed
        /// (bufsz:fixedBlockLength) until set_block_length().
        std::uint32_t block_length = 256;
        std::uint32_t atom_capacity = 8192; ///< bytes per atom port buffer
        /// Atom inputs start this many bytes into their 8-byte aligned buffers. 4 is what jalv
        /// 1.6.6 does (its sequences are only 4-byte aligned): InstanceOptions::atom_input_offset.
        std::uint32_t input_offset = 0;
        /// Bytes of the worker's rings: InstanceOptions::worker_queue (8 refuses every request).
        std::size_t worker_queue = 65536;
        /// Where lilv looks for bundles; empty: $LV2_PATH (the build tree's lv2/ when unset).
        std::string lv2_path;
    };

    /// A control port: assigning queues the value (Instance::set_control), which the plugin
    /// gets at the start of the next period; reading gives Instance::control() (for an output,
    /// what the plugin wrote in the latest period).
    class Control {
    public:
        Control(host::Instance& instance, std::uint32_t index)
            : instance_(instance), index_(index) {}
        Control& operator=(float value) {
            instance_.set_control(index_, value);
            return *this;
        }
        operator float() const { return instance_.control(index_); }
        friend std::ostream& operator<<(std::ostream& out, const Control& control) {
            return out << static_cast<float>(control);
        }

    private:
        host::Instance& instance_;
        std::uint32_t index_;
    };

    /// Throws as host::Instance does (PluginNotFound, MissingFeature, InstantiationError).
    Lv2TestHost(const std::string& plugin_uri, const Options& options);
    ~Lv2TestHost();
    Lv2TestHost(const Lv2TestHost&) = delete;
    Lv2TestHost& operator=(const Lv2TestHost&) = delete;

    const LilvPlugin* plugin() const { return world_.plugin(uri_); }
    LilvWorld* world() const { return world_.lilv(); }
    LV2_URID map(const char* uri) { return world_.urids().map(uri); }
    LV2_URID_Map* map_feature() { return world_.urids().map_feature(); }
    /// What the plugin logged through log:log so far, one entry per message (those logged in
    /// run() once the worker's thread has passed them on, within 20 ms).
    std::vector<std::string> log_messages() const;

    /// The plugin's state (Instance::save_state), in Turtle, with `uri` as its subject.
    std::string save_state(const std::string& uri = "urn:duet:test:state") const;
    /// Restores a state from save_state()'s Turtle: the plugin's properties, and the input
    /// control ports' values as well when `ports` (Instance::restore_state; without,
    /// Instance::restore_properties, as a host that keeps only the plugin's properties).
    void restore_state(const std::string& turtle, bool ports);

    Control control(const std::string& symbol);
    /// Capacity the host gives output port `symbol` from the next period on (up to
    /// Options::atom_capacity): PortIo::atom_out_capacity.
    void set_output_capacity(const std::string& symbol, std::uint32_t bytes);

    /// A MIDI message for atom input `symbol` at `frame` on the host's clock (not yet run).
    void queue_midi(const std::string& symbol, std::uint64_t frame,
                    std::span<const std::uint8_t> bytes);
    /// Any atom for atom input `symbol` at `frame`: its type and body (e.g. an atom:Object's
    /// LV2_Atom_Object_Body and properties).
    void queue_atom(const std::string& symbol, std::uint64_t frame, LV2_URID type,
                    std::span<const std::uint8_t> body);
    /// A time:Position for atom input `symbol` at `frame`, written with LV2's forge as jalv
    /// writes one: the host's clock is at `frame` (time:frame) and runs (time:speed 1).
    void queue_position(const std::string& symbol, std::uint64_t frame);

    /// Runs periods of the block length until the clock has gone `frames` on (rounded up to a
    /// period, as JACK and host::OfflineGraph run whole periods).
    void run(std::uint64_t frames);
    /// Changes the block length (Instance::set_block_length): the plugin is deactivated and
    /// activated again, as when JACK's buffer size changes.
    void set_block_length(std::uint32_t frames) { instance_->set_block_length(frames); }
    /// The host's clock moves on by `frames` without running the plugin (cycles an audio driver
    /// skipped). The Instance sees its clock jump, and tells the plugin (time:Position) where
    /// it supports it. Atoms queued in them come at the first frame of the next period, late, as
    /// JACK delivers a skipped cycle's MIDI.
    void skip(std::uint64_t frames) { clock_ += frames; }
    /// As skip(), but the clock the Instance is given runs on as if these cycles had been run: it
    /// cannot tell the plugin, as a host that sends no time:Position.
    void skip_unannounced(std::uint64_t frames) {
        clock_ += frames;
        unannounced_ += frames;
    }
    std::uint64_t clock() const { return clock_; }

    /// The atoms output port `symbol` has written since the last call.
    std::vector<OutputAtom> take_output(const std::string& symbol);
    /// Allocations counted on the thread that called Instance::process, in all its calls.
    std::size_t allocations() const { return allocations_; }
    /// Worker requests worked so far, and requests refused.
    std::size_t work_done() const { return instance_->work_done(); }
    std::size_t work_refused() const { return instance_->work_refused(); }
    /// Waits until the worker has worked `count` requests in all, for `timeout` at most; whether
    /// it has.
    bool wait_for_work(std::size_t count,
                       std::chrono::milliseconds timeout = std::chrono::seconds(10)) const;

private:
    std::uint32_t index(const std::string& symbol) const { return instance_->port(symbol).index; }

    std::string uri_;
    host::World world_;
    mutable std::mutex log_mutex_;
    std::vector<std::string> log_messages_;
    std::unique_ptr<host::Instance> instance_;
    std::unique_ptr<QueuedPortIo> io_;
    std::uint64_t clock_ = 0;
    std::uint64_t unannounced_ = 0; ///< frames skip_unannounced() kept from the Instance's clock
    std::size_t allocations_ = 0;
};

} // namespace duet::test
