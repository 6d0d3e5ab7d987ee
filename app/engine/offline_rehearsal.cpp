#include "engine/offline_rehearsal.hpp"

#include "accompanist.lv2/accompanist_uris.hpp"
#include "accompany/offline.hpp"
#include "engine/session_plugins.hpp"
#include "host/host_error.hpp"
#include "meter.lv2/meter_uris.hpp"
#include "paths/paths.hpp"
#include "robot.lv2/robot_uris.hpp"
#include "synth/soundfont.hpp"

#include <cmath>
#include <stdexcept>

#include <lv2/midi/midi.h>

namespace duet::engine {

namespace acc = duet::plugins::accompanist;
namespace met = duet::plugins::meter;
namespace rob = duet::plugins::robot;

namespace {

/// The MIDI messages of `events` as midi::MidiEvents at their frames.
std::vector<midi::MidiEvent> midi_events(const std::vector<host::AtomEvent>& events) {
    std::vector<midi::MidiEvent> out;
    for (const host::AtomEvent& e : events) {
        if (e.body.empty() || e.body.size() > midi::MidiEvent::max_size)
            continue;
        midi::MidiEvent m;
        m.frame = static_cast<std::uint32_t>(e.frame);
        m.size = static_cast<std::uint8_t>(e.body.size());
        std::copy(e.body.begin(), e.body.end(), m.bytes.begin());
        out.push_back(m);
    }
    return out;
}

} // namespace

OfflineRehearsal::OfflineRehearsal(const Session& session, OfflineOptions options)
    : session_(session), options_(std::move(options)) {
    if (!session_.player.enabled)
        throw std::invalid_argument("an offline rehearsal needs the session's player and melody");
    played_ = perform(session_.player, resolve(session_.player.melody));
    if (session_.synth.enabled) {
        if (!session_.synth.soundfont.empty())
            soundfont_ = resolve(session_.synth.soundfont);
        else if (const auto found = synth::find_soundfont())
            soundfont_ = *found;
    }
    world_ =
        std::make_unique<host::World>(options_.lv2_path ? options_.lv2_path : paths::lv2_path());
    say("lv2: plugins from " + world_->search_path());
    graph_ =
        std::make_unique<host::OfflineGraph>(*world_, options_.sample_rate, options_.block_length);
    for (const PluginEntry& entry : session_.plugins) {
        host::Instance& instance = graph_->add_plugin(entry.uri, entry.name);
        apply_entry(instance, entry, session_.robot.mode);
        say("plugin: " + entry.name + " (" + entry.uri + ")" +
            (entry.bypassed ? ", bypassed" : "") +
            (entry.uri == rob::uris::plugin ? ", the arm simulated on the offline clock" : ""));
    }
    player_port_ = session_.player.client_name + ":midi_out";

    // The arm reports the lead it needs from its first period on: the accompanist is told it
    // before the first note (as Rehearsal waits for it, here on the offline clock).
    PatchClients parts;
    parts.accompanist = accompanist() ? graph_->client_of(*accompanist()) : "";
    parts.robot = robot() ? graph_->client_of(*robot()) : "";
    parts.meter = meter() ? graph_->client_of(*meter()) : "";
    parts.player_port = player_port_;
    std::vector<Connection> wanted = default_connections(parts);
    wanted.insert(wanted.end(), session_.connections.begin(), session_.connections.end());
    for (const Connection& c : wanted)
        if (c.source != player_port_)
            connect_if_possible(c.source, c.destination);
    if (host::Instance* arm = robot(); arm && !arm->bypassed()) {
        const auto limit = static_cast<std::int64_t>(3.0 * options_.sample_rate);
        while (!(arm->control(rob::symbols::lead) > 0.0f) && graph_->clock() < limit)
            graph_->run_period();
    }
    follow_arm();

    // The player starts half a second on, as `duet` starts it.
    start_ = graph_->clock() + static_cast<std::int64_t>(std::llround(0.5 * options_.sample_rate));
    const LV2_URID midi = world_->urids().map(LV2_MIDI__MidiEvent);
    std::vector<host::AtomEvent> events;
    for (const accompany::TimedMessage& m :
         accompany::to_messages(played_.notes, options_.sample_rate)) {
        const auto data = m.message.data();
        events.push_back({start_ + m.frame, midi, {data.begin(), data.end()}});
    }
    graph_->add_source(player_port_, std::move(events));
    for (const Connection& c : wanted)
        if (c.source == player_port_)
            connect_if_possible(c.source, c.destination);
    say("player: " + player_port_ + " plays " + played_.melody_path.string() + " (" +
        std::to_string(played_.notes.size()) + " notes)");
}

OfflineRehearsal::~OfflineRehearsal() = default;

host::Instance* OfflineRehearsal::first(const char* uri) const {
    for (host::Instance* instance : graph_->plugins())
        if (instance->uri() == uri)
            return instance;
    return nullptr;
}

host::Instance* OfflineRehearsal::accompanist() const {
    return first(acc::uris::plugin);
}
host::Instance* OfflineRehearsal::robot() const {
    return first(rob::uris::plugin);
}
host::Instance* OfflineRehearsal::meter() const {
    return first(met::uris::plugin);
}

void OfflineRehearsal::say(const std::string& line) const {
    if (options_.say)
        options_.say(line);
}

std::filesystem::path OfflineRehearsal::resolve(const std::string& path) const {
    const std::filesystem::path p(path);
    if (p.is_absolute() || options_.base_dir.empty())
        return p;
    return options_.base_dir / p;
}

void OfflineRehearsal::connect_if_possible(const std::string& source,
                                           const std::string& destination) {
    if (!graph_->has_port(source) || !graph_->has_port(destination)) {
        say("offline: " + source + " -> " + destination + " left out (not in the offline graph)");
        return;
    }
    graph_->connect(source, destination);
}

void OfflineRehearsal::follow_arm() {
    ArmView view;
    if (host::Instance* a = accompanist()) {
        view.accompanist = a;
        view.accompanist_client = graph_->client_of(*a);
    }
    if (host::Instance* r = robot()) {
        view.arm = r;
        view.arm_client = graph_->client_of(*r);
    }
    view.cues_reach_arm =
        view.accompanist && view.arm &&
        graph_->connected(port_name(view.accompanist_client, acc::symbols::cue_out),
                          port_name(view.arm_client, rob::symbols::cue_in));
    view.piano_port = session_.robot.piano_port;
    arm_ = derive_arm_link(view);
    if (arm_.arm_active && arm_.mode == "robot") {
        // Offline no piano sounds: the simulated arm's keys stand for it.
        arm_.partner = PartnerSource::arm_keys;
        arm_.partner_port = port_name(view.arm_client, rob::symbols::keys_out);
        arm_.synth_port = arm_.partner_port;
    }
    if (host::Instance* a = accompanist()) {
        a->set_control(acc::symbols::lead, static_cast<float>(arm_.lead));
        a->set_control(acc::symbols::anticipate, arm_.arm_active ? 1.0f : 0.0f);
    }
    // The meter measures the partner, and only it (ArmLink's managed sources).
    if (host::Instance* m = meter()) {
        const std::string partner_in = port_name(graph_->client_of(*m), met::symbols::partner_in);
        std::vector<std::string> managed;
        if (view.accompanist)
            managed.push_back(port_name(view.accompanist_client, acc::symbols::chords_out));
        if (view.arm)
            managed.push_back(port_name(view.arm_client, rob::symbols::keys_out));
        for (const std::string& source : managed)
            if (source != arm_.partner_port && graph_->connected(source, partner_in))
                graph_->disconnect(source, partner_in);
        if (!arm_.partner_port.empty() && graph_->has_port(arm_.partner_port))
            graph_->connect(arm_.partner_port, partner_in);
    }
    if (!arm_.partner_port.empty() && graph_->has_port(arm_.partner_port))
        graph_->record(arm_.partner_port);
    if (host::Instance* m = meter())
        graph_->record(port_name(graph_->client_of(*m), met::symbols::notify));
    if (host::Instance* a = accompanist())
        graph_->record(port_name(graph_->client_of(*a), acc::symbols::notify));
    char line[160];
    std::snprintf(line, sizeof line, "partner: %s (%s); lead %.3f s%s", arm_.partner_port.c_str(),
                  std::string(name(arm_.partner)).c_str(), arm_.lead,
                  arm_.arm_active ? ", anticipating" : "");
    say(line);
}

RecordedTake OfflineRehearsal::play(double tail) {
    double last = 0.0;
    for (const midi::Note& n : played_.notes)
        last = std::max(last, n.off);
    const auto end =
        start_ + static_cast<std::int64_t>(std::llround((last + tail) * options_.sample_rate));
    graph_->run(end - graph_->clock());

    RecordedTake take;
    take.sample_rate = options_.sample_rate;
    take.melody = played_.notes;
    take.bpm = played_.bpm;
    take.beats_per_bar = played_.beats_per_bar;
    take.melody_source = played_.melody_path.string();
    take.partner_source = arm_.partner_port;
    take.partner = std::string(name(arm_.partner));
    take.soundfont = soundfont_;
    const auto start = static_cast<jack_nframes_t>(start_);
    if (!arm_.partner_port.empty() && graph_->has_port(arm_.partner_port)) {
        const std::vector<midi::MidiEvent> partner =
            midi_events(graph_->recorded(arm_.partner_port));
        take.chords = notes_from(partner, start, options_.sample_rate);
        take.still_sounding = sounding_at_end(partner);
    }
    if (host::Instance* m = meter()) {
        take.meter = control_outputs(*m);
        const met::BarMessageReader reader(
            [this](const char* uri) { return world_->urids().map(uri); });
        std::vector<met::BarMessage> messages;
        for (const host::AtomEvent& e :
             graph_->recorded(port_name(graph_->client_of(*m), met::symbols::notify))) {
            std::string problem;
            if (auto message = reader.read(e.frame - start_, e.type, e.body.data(),
                                           static_cast<std::uint32_t>(e.body.size()), problem))
                messages.push_back(*message);
            else
                say("meter: a message left out: " + problem);
        }
        take.meter_bars = met::latest_per_bar(messages);
    }
    if (host::Instance* r = robot())
        take.robot = control_outputs(*r);
    if (host::Instance* a = accompanist()) {
        take.accompanist = control_outputs(*a);
        take.accompanist_controls = control_inputs(*a);
        const acc::BarReportReader reader(
            [this](const char* uri) { return world_->urids().map(uri); });
        for (const host::AtomEvent& e :
             graph_->recorded(port_name(graph_->client_of(*a), acc::symbols::notify))) {
            std::string problem;
            if (auto report = reader.read(e.frame - start_, e.type, e.body.data(),
                                          static_cast<std::uint32_t>(e.body.size()), problem))
                take.accompanist_bars.push_back(*report);
            else
                say("accompanist: a report left out: " + problem);
        }
    }
    for (host::Instance* instance : graph_->plugins())
        take.events_lost += instance->midi_dropped();
    return take;
}

} // namespace duet::engine
