#include "host/offline_graph.hpp"

#include "host/host_error.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

namespace duet::host {
namespace offline {

/// A MIDI message of one period, at its frame in the period.
struct Message {
    std::uint32_t frame = 0;
    std::vector<std::uint8_t> bytes;
};

} // namespace offline

using offline::Message;

namespace {

bool carries_audio(const PortInfo& port) {
    return port.kind == PortKind::audio || port.kind == PortKind::cv;
}

bool carries_midi(const PortInfo& port) {
    return port.kind == PortKind::atom && port.midi;
}

} // namespace

struct OfflineGraph::Source {
    std::vector<AtomEvent> events;
    std::size_t next = 0;
    std::vector<Message> period; ///< this period's
};

/// One instance in the graph, and the buffers behind its ports.
struct OfflineGraph::Node final : PortIo {
    /// Where an input's events or samples come from.
    struct Feed {
        const Node* node = nullptr; ///< a plugin's output ...
        std::uint32_t index = 0;
        const Source* source = nullptr; ///< ... or a source
    };

    std::string client;
    std::unique_ptr<Instance> instance;
    std::vector<std::vector<Message>> midi_out;     ///< by port index: this period's MIDI out
    std::vector<std::vector<float>> audio_ports;    ///< by port index
    std::vector<std::vector<Feed>> feeds;           ///< by input port index
    std::vector<std::vector<AtomEvent>*> recording; ///< by output port index, or null
    std::int64_t period_start = 0;
    std::vector<const Message*> merged; ///< midi_in's scratch

    float* audio(std::uint32_t index, std::uint32_t frames) noexcept override {
        std::vector<float>& buffer = audio_ports[index];
        if (instance->ports()[index].is_input()) {
            std::fill(buffer.begin(), buffer.end(), 0.0f);
            for (const Feed& feed : feeds[index])
                if (feed.node != nullptr) {
                    const std::vector<float>& from = feed.node->audio_ports[feed.index];
                    for (std::uint32_t i = 0; i < frames && i < from.size(); ++i)
                        buffer[i] += from[i];
                }
        }
        return buffer.data();
    }

    void midi_in(std::uint32_t index, LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                 MidiCounts& counts) noexcept override {
        merged.clear();
        for (const Feed& feed : feeds[index]) {
            const std::vector<Message>& from =
                feed.node != nullptr ? feed.node->midi_out[feed.index] : feed.source->period;
            for (const Message& m : from)
                merged.push_back(&m);
        }
        std::stable_sort(merged.begin(), merged.end(),
                         [](const Message* a, const Message* b) { return a->frame < b->frame; });
        for (const Message* m : merged)
            if (!append_midi(sequence, capacity, m->frame, m->bytes.data(),
                             static_cast<std::uint32_t>(m->bytes.size()), instance->atom_urids()))
                ++counts.dropped;
    }

    void atom_out(std::uint32_t index, const LV2_Atom_Sequence* sequence, std::uint32_t capacity,
                  std::uint32_t frames, MidiCounts& counts) noexcept override {
        const AtomUrids& urids = instance->atom_urids();
        std::vector<AtomEvent>* record = recording[index];
        if (carries_midi(instance->ports()[index])) {
            std::vector<Message>& out = midi_out[index];
            out.clear();
            for_each_midi_out(
                sequence, capacity, frames, urids, counts,
                [&](std::uint32_t frame, const std::uint8_t* data, std::uint32_t size) {
                    out.push_back({frame, {data, data + size}});
                    if (record != nullptr)
                        record->push_back(
                            {period_start + frame, urids.midi_event, {data, data + size}});
                    return true;
                });
            return;
        }
        if (record == nullptr || !readable_sequence(sequence, capacity, urids))
            return;
        LV2_ATOM_SEQUENCE_FOREACH(sequence, event) {
            const auto* body = static_cast<const std::uint8_t*>(LV2_ATOM_BODY_CONST(&event->body));
            const std::int64_t frame =
                std::clamp<std::int64_t>(event->time.frames, 0, std::int64_t{frames} - 1);
            record->push_back(
                {period_start + frame, event->body.type, {body, body + event->body.size}});
        }
    }
};

OfflineGraph::OfflineGraph(World& world, double sample_rate, std::uint32_t block_length)
    : world_(world), sample_rate_(sample_rate), block_length_(block_length) {
    if (!(sample_rate > 0.0) || block_length == 0)
        throw std::invalid_argument("an offline graph needs a sample rate and a block length");
}

OfflineGraph::~OfflineGraph() = default;

Instance& OfflineGraph::add_plugin(const std::string& uri, const std::string& client,
                                   const InstanceOptions& options) {
    if (plugin(client) != nullptr || client.empty())
        throw HostError("the offline graph already has a client named '" + client + "'");
    auto node = std::make_unique<Node>();
    node->client = client;
    node->instance = std::make_unique<Instance>(world_, uri, sample_rate_, block_length_, options,
                                                Pace::free_wheel);
    const std::size_t count = node->instance->ports().size();
    node->midi_out.resize(count);
    node->audio_ports.resize(count);
    node->feeds.resize(count);
    node->recording.assign(count, nullptr);
    for (const PortInfo& port : node->instance->ports())
        if (carries_audio(port))
            node->audio_ports[port.index].assign(block_length_, 0.0f);
    nodes_.push_back(std::move(node));
    ordered_ = false;
    return *nodes_.back()->instance;
}

Instance* OfflineGraph::plugin(const std::string& client) const {
    for (const auto& node : nodes_)
        if (node->client == client)
            return node->instance.get();
    return nullptr;
}

std::vector<Instance*> OfflineGraph::plugins() const {
    std::vector<Instance*> out;
    for (const auto& node : nodes_)
        out.push_back(node->instance.get());
    return out;
}

const std::string& OfflineGraph::client_of(const Instance& instance) const {
    for (const auto& node : nodes_)
        if (node->instance.get() == &instance)
            return node->client;
    throw HostError("LV2 plugin '" + instance.name() + "' is not in this offline graph");
}

void OfflineGraph::add_source(const std::string& port, std::vector<AtomEvent> events) {
    if (sources_.count(port) != 0 || has_port(port))
        throw HostError("the offline graph already has a port named '" + port + "'");
    std::stable_sort(events.begin(), events.end(),
                     [](const AtomEvent& a, const AtomEvent& b) { return a.frame < b.frame; });
    auto source = std::make_unique<Source>();
    source->events = std::move(events);
    sources_.emplace(port, std::move(source));
    ordered_ = false;
}

OfflineGraph::Node& OfflineGraph::node_of(const std::string& port, std::uint32_t& index) const {
    const std::size_t colon = port.rfind(':');
    if (colon != std::string::npos)
        for (const auto& node : nodes_)
            if (port.compare(0, colon, node->client) == 0 && node->client.size() == colon)
                for (const PortInfo& info : node->instance->ports())
                    if (info.symbol == port.substr(colon + 1) &&
                        (carries_audio(info) || info.kind == PortKind::atom)) {
                        index = info.index;
                        return *node;
                    }
    throw HostError("the offline graph has no port '" + port + "'");
}

bool OfflineGraph::has_port(const std::string& port) const {
    if (sources_.count(port) != 0)
        return true;
    try {
        std::uint32_t index = 0;
        node_of(port, index);
        return true;
    } catch (const HostError&) {
        return false;
    }
}

void OfflineGraph::connect(const std::string& source, const std::string& destination) {
    std::uint32_t to = 0;
    Node& sink = node_of(destination, to);
    const PortInfo& input = sink.instance->ports()[to];
    if (!input.is_input())
        throw HostError("'" + destination + "' is not an input");
    Node::Feed wanted;
    if (const auto found = sources_.find(source); found != sources_.end()) {
        if (!carries_midi(input))
            throw HostError("'" + source + "' plays MIDI, and '" + destination + "' takes none");
        wanted.source = found->second.get();
    } else {
        std::uint32_t from = 0;
        const Node& feeder = node_of(source, from);
        const PortInfo& output = feeder.instance->ports()[from];
        if (!output.is_output())
            throw HostError("'" + source + "' is not an output");
        if (carries_midi(output) != carries_midi(input) ||
            carries_audio(output) != carries_audio(input) ||
            !(carries_midi(input) || carries_audio(input)))
            throw HostError("'" + source + "' and '" + destination +
                            "' do not carry MIDI or audio alike");
        wanted.node = &feeder;
        wanted.index = from;
    }
    for (const Node::Feed& feed : sink.feeds[to])
        if (feed.node == wanted.node && feed.index == wanted.index && feed.source == wanted.source)
            return; // connected already
    sink.feeds[to].push_back(wanted);
    ordered_ = false;
}

void OfflineGraph::disconnect(const std::string& source, const std::string& destination) {
    std::uint32_t to = 0;
    Node& sink = node_of(destination, to);
    std::erase_if(sink.feeds[to], [&](const Node::Feed& feed) {
        if (feed.source != nullptr) {
            const auto found = sources_.find(source);
            return found != sources_.end() && found->second.get() == feed.source;
        }
        return feed.node->client + ":" + feed.node->instance->ports()[feed.index].symbol == source;
    });
    ordered_ = false;
}

bool OfflineGraph::connected(const std::string& source, const std::string& destination) const {
    for (const auto& [from, to] : connections())
        if (from == source && to == destination)
            return true;
    return false;
}

std::vector<std::pair<std::string, std::string>> OfflineGraph::connections() const {
    std::vector<std::pair<std::string, std::string>> out;
    for (const auto& node : nodes_)
        for (const PortInfo& port : node->instance->ports())
            for (const Node::Feed& feed : node->feeds[port.index]) {
                std::string from;
                if (feed.node != nullptr)
                    from =
                        feed.node->client + ":" + feed.node->instance->ports()[feed.index].symbol;
                else
                    for (const auto& [name, source] : sources_)
                        if (source.get() == feed.source)
                            from = name;
                out.emplace_back(from, node->client + ":" + port.symbol);
            }
    std::sort(out.begin(), out.end());
    return out;
}

void OfflineGraph::record(const std::string& port) {
    std::uint32_t index = 0;
    Node& node = node_of(port, index);
    if (!node.instance->ports()[index].is_output())
        throw HostError("'" + port + "' is not an output to record");
    node.recording[index] = &recorded_[port];
}

const std::vector<AtomEvent>& OfflineGraph::recorded(const std::string& port) const {
    const auto found = recorded_.find(port);
    if (found == recorded_.end())
        throw HostError("'" + port + "' is not being recorded");
    return found->second;
}

void OfflineGraph::order() {
    // Kahn's algorithm over the plugin-to-plugin edges; what a cycle leaves, in the order added.
    std::map<const Node*, int> feeding_in;
    for (const auto& node : nodes_) {
        std::set<const Node*> from;
        for (const auto& feeds : node->feeds)
            for (const Node::Feed& feed : feeds)
                if (feed.node != nullptr && feed.node != node.get())
                    from.insert(feed.node);
        feeding_in[node.get()] = static_cast<int>(from.size());
    }
    running_order_.clear();
    std::vector<bool> placed(nodes_.size(), false);
    while (running_order_.size() < nodes_.size()) {
        bool progressed = false;
        for (std::size_t i = 0; i < nodes_.size(); ++i) {
            if (placed[i] || feeding_in[nodes_[i].get()] > 0)
                continue;
            placed[i] = true;
            progressed = true;
            running_order_.push_back(nodes_[i].get());
            for (const auto& other : nodes_) {
                bool fed = false;
                for (const auto& feeds : other->feeds)
                    for (const Node::Feed& feed : feeds)
                        fed = fed || (feed.node == nodes_[i].get() && other.get() != feed.node);
                if (fed)
                    --feeding_in[other.get()];
            }
            break;
        }
        if (!progressed)
            for (std::size_t i = 0; i < nodes_.size(); ++i)
                if (!placed[i]) {
                    placed[i] = true;
                    running_order_.push_back(nodes_[i].get());
                    feeding_in[nodes_[i].get()] = 0;
                    break;
                }
    }
    ordered_ = true;
}

void OfflineGraph::run_period() {
    if (!ordered_)
        order();
    const std::int64_t end = clock_ + block_length_;
    for (auto& [name, source] : sources_) {
        source->period.clear();
        while (source->next < source->events.size() && source->events[source->next].frame < end) {
            const AtomEvent& e = source->events[source->next++];
            const std::int64_t frame = std::max<std::int64_t>(e.frame - clock_, 0);
            source->period.push_back({static_cast<std::uint32_t>(frame), e.body});
        }
    }
    for (Node* node : running_order_) {
        node->period_start = clock_;
        node->instance->process(block_length_, clock_, *node);
    }
    clock_ = end;
}

void OfflineGraph::run(std::int64_t frames) {
    const std::int64_t until = clock_ + frames;
    while (clock_ < until)
        run_period();
}

} // namespace duet::host
