#pragma once

#include "host/atom_event.hpp"
#include "host/instance.hpp"

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <lv2/urid/urid.h>

namespace duet::host {

/// The offline backend: several Instances, connected as JACK would connect their clients, run
/// period by period from a simulated clock, as fast as they compute (free-wheeling).
///
/// Ports are named as on JACK, "client:symbol", each instance being a client of the name it was
/// added with. In each period the instances run in the order of their connections (a source
/// before what it feeds; in a cycle, the rest in the order added, the edge back carrying the
/// previous period's events, as on JACK). An input gets the MIDI of every output and source
/// connected to it, merged in frame order; an audio input the sum of the audio outputs connected
/// to it. As on JACK, only MIDI travels between atom ports, with the same rules (frames clamped
/// into the period and kept in order): a plugin hears the same events at the same frames as it
/// would from a JACK client. The clock starts at 0 and each instance is told where it is at its
/// first period (time:Position).
///
/// Sources play MIDI into the graph (the built-in player's melody); any output may be recorded,
/// with its non-MIDI atoms too. Every instance runs free-wheeling (Pace::free_wheel): workers
/// synchronous, lv2:freeWheeling 1, so a render comes out the same every time.
///
/// One thread (the owner's) makes, edits and runs the graph. run() allocates (events recorded):
/// it is not real-time, and needs not be.
class OfflineGraph {
public:
    /// Throws std::invalid_argument for a rate or block length of 0.
    OfflineGraph(World& world, double sample_rate, std::uint32_t block_length);
    ~OfflineGraph();
    OfflineGraph(const OfflineGraph&) = delete;
    OfflineGraph& operator=(const OfflineGraph&) = delete;

    /// Instantiates plugin `uri` as client `client` (options.client_name is ignored). Throws as
    /// Instance does, or HostError when the name is taken.
    Instance& add_plugin(const std::string& uri, const std::string& client,
                         const InstanceOptions& options = {});
    /// The instance of client `client`, or nullptr.
    Instance* plugin(const std::string& client) const;
    /// The instances in the order added.
    std::vector<Instance*> plugins() const;
    /// The client name of `instance` (one of plugins()).
    const std::string& client_of(const Instance& instance) const;

    /// A MIDI source, `port` ("Duet Player:midi_out"), playing `events` (sorted by frame; each a
    /// MIDI message) into what it is connected to. Throws HostError when the name is taken.
    void add_source(const std::string& port, std::vector<AtomEvent> events);

    /// Connects output `source` (a plugin's output port or a source) to input `destination`.
    /// Throws HostError naming a port that does not exist, or ports of different kinds.
    void connect(const std::string& source, const std::string& destination);
    void disconnect(const std::string& source, const std::string& destination);
    bool connected(const std::string& source, const std::string& destination) const;
    /// Every connection, as (source, destination), sorted.
    std::vector<std::pair<std::string, std::string>> connections() const;
    /// Whether `port` names a port of the graph: a source, or a plugin's audio, CV or atom port
    /// (only MIDI and audio connect; any atom output can be recorded).
    bool has_port(const std::string& port) const;

    /// Records every event output `port` ("Duet Meter:notify") writes from now on.
    void record(const std::string& port);
    /// What `port` has written since record(port).
    const std::vector<AtomEvent>& recorded(const std::string& port) const;

    /// Runs whole periods until the clock has gone `frames` on (rounded up to a period).
    void run(std::int64_t frames);
    /// Runs one period.
    void run_period();
    /// The clock: the first frame of the next period.
    std::int64_t clock() const { return clock_; }
    double sample_rate() const { return sample_rate_; }
    std::uint32_t block_length() const { return block_length_; }
    World& world() { return world_; }

private:
    struct Node;
    struct Source;
    void order();
    Node& node_of(const std::string& port, std::uint32_t& index) const;

    World& world_;
    double sample_rate_;
    std::uint32_t block_length_;
    std::int64_t clock_ = 0;
    std::vector<std::unique_ptr<Node>> nodes_; ///< in the order added
    std::vector<Node*> running_order_;         ///< sources' consumers after the sources
    bool ordered_ = false;
    std::map<std::string, std::unique_ptr<Source>> sources_;
    std::map<std::string, std::vector<AtomEvent>> recorded_;
};

} // namespace duet::host
